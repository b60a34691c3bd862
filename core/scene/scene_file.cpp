// Scene files: a SAX parse that records where each key and value starts, then a schema walk
// that reports every error at the position of what is wrong.
#include "scene/scene_file.hpp"

#include "plugin/plugin_id.hpp"
#include "util/printable.hpp"

#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <system_error>

#include <sys/stat.h>

namespace atl::scene {
namespace {

constexpr int kFormatVersion = 1; // the only scene format version this host reads
constexpr int kMaxOutputSize = 16384;

// nlohmann's input adapters hide how far the lexer has read; this iterator publishes it so a
// SAX callback can find the token that was just scanned.
class CountingIterator {
public:
    using iterator_category = std::input_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char *;
    using reference = const char &;

    CountingIterator(const char *text, std::size_t pos, std::size_t *consumed)
        : text_(text), pos_(pos), consumed_(consumed) {}
    reference operator*() const { return text_[pos_]; }
    CountingIterator &operator++() {
        *consumed_ = ++pos_;
        return *this;
    }
    CountingIterator operator++(int) {
        CountingIterator old = *this;
        ++*this;
        return old;
    }
    bool operator==(const CountingIterator &other) const { return pos_ == other.pos_; }

private:
    const char *text_;
    std::size_t pos_;
    std::size_t *consumed_;
};

// Byte offset -> line and column (in code points). Queries come in increasing order, so a
// cursor that only moves forward keeps the whole parse linear.
class Locator {
public:
    explicit Locator(const std::string &text) : text_(text) {}
    SourcePos at(std::size_t offset) {
        if (offset < offset_) {
            offset_ = 0;
            pos_ = {1, 1};
        }
        for (; offset_ < offset && offset_ < text_.size(); ++offset_) {
            const auto c = static_cast<unsigned char>(text_[offset_]);
            if (c == '\n') {
                ++pos_.line;
                pos_.column = 1;
            } else if ((c & 0xC0) != 0x80) { // UTF-8 continuation bytes share their lead's column
                ++pos_.column;
            }
        }
        return pos_;
    }

private:
    const std::string &text_;
    std::size_t offset_ = 0;
    SourcePos pos_{1, 1};
};

std::string format_where(const std::string &path, SourcePos pos) {
    if (pos.line == 0) return path;
    return path + ":" + std::to_string(pos.line) + ":" + std::to_string(pos.column);
}

std::string show(float value) {
    char buffer[32];
    return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

std::string json_quote(const std::string &key) { return Json(key).dump(-1, ' ', true); }

// "200", "string \"wide\"", "array [1,2]": names the JSON type except for plain numbers.
std::string describe(const Json &value) {
    std::string text = value.dump(-1, ' ', true);
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    if (value.is_number()) return text;
    if (value.is_null()) return "null";
    return std::string(value.type_name()) + " " + text;
}

// Builds the ordered document and records positions. Errors are thrown from the callbacks.
class Builder final : public nlohmann::json_sax<Json> {
public:
    Builder(const std::string &text, const std::string &path, const std::size_t &consumed, PositionMap &positions)
        : text_(text), path_(path), consumed_(consumed), positions_(positions), locator_(text) {}

    Json root;

    bool null() override { return add(nullptr, consumed_ - 4); }
    bool boolean(bool value) override { return add(value, consumed_ - (value ? 4 : 5)); }
    bool number_integer(number_integer_t value) override { return add(value, number_start()); }
    bool number_unsigned(number_unsigned_t value) override { return add(value, number_start()); }
    bool number_float(number_float_t value, const string_t &) override { return add(value, number_start()); }
    bool string(string_t &value) override { return add(std::move(value), string_start()); }
    bool binary(binary_t &) override { return false; } // JSON text never produces binary
    bool start_object(std::size_t) override { return open(Json::object()); }
    bool start_array(std::size_t) override { return open(Json::array()); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }

    bool key(string_t &key) override {
        const SourcePos pos = locator_.at(string_start());
        if (const PositionMap::Entry *first = positions_.find(stack_.back().id, key))
            throw SceneError(format_where(path_, pos) + ": duplicate key " + json_quote(key) + " (first at line " +
                             std::to_string(first->key.line) + ", column " + std::to_string(first->key.column) + ")");
        key_ = std::move(key);
        key_pos_ = pos;
        return true;
    }

    bool parse_error(std::size_t byte, const std::string &, const nlohmann::detail::exception &error) override {
        // `byte` counts the characters read, including the one that failed (or end of input).
        const SourcePos pos = locator_.at(byte > 0 ? byte - 1 : 0);
        // what() is "[json.exception.parse_error.101] parse error at line L, column C: reason"
        // (or "[json.exception.out_of_range.406] reason"); our position replaces nlohmann's.
        std::string reason = error.what();
        auto drop_through = [&](const char *prefix, const char *separator) {
            const auto end = reason.find(separator);
            if (reason.starts_with(prefix) && end != std::string::npos) reason.erase(0, end + std::strlen(separator));
        };
        drop_through("[json.exception.", "] ");
        drop_through("parse error", ": ");
        // The reason quotes the token read so far ("last read: '...'"): raw bytes of a damaged
        // file, possibly all of an unterminated string.
        constexpr std::size_t kMaxReason = 200;
        if (reason.size() > kMaxReason) reason = reason.substr(0, kMaxReason - 3) + "...";
        throw SceneError(format_where(path_, pos) + ": invalid JSON: " + util::printable(reason));
    }

private:
    struct Open {
        Json *node;
        PositionMap::Id id;
    };

    bool add(Json value, std::size_t start) {
        insert(std::move(value), start);
        return true;
    }
    bool open(Json container) {
        // Before the container is built: depth is what a hostile file multiplies cost with.
        if (stack_.size() == kMaxSceneDepth)
            throw SceneError(format_where(path_, locator_.at(consumed_ - 1)) + ": nesting deeper than the limit of " +
                             std::to_string(kMaxSceneDepth) +
                             " arrays and objects inside one another; a scene needs a few levels, "
                             "so check for unbalanced brackets or flatten the structure");
        stack_.push_back(insert(std::move(container), consumed_ - 1));
        return true;
    }
    bool close() {
        stack_.pop_back();
        return true;
    }

    // Containers on the stack stay put: a parent only grows after its open child is closed.
    Open insert(Json value, std::size_t start) {
        const SourcePos pos = locator_.at(start);
        if (stack_.empty()) {
            root = std::move(value);
            return {&root, positions_.add(0, {}, pos)};
        }
        const auto [parent_node, parent] = stack_.back();
        if (parent_node->is_array()) {
            std::string index = std::to_string(parent_node->size());
            parent_node->push_back(std::move(value));
            return {&parent_node->back(), positions_.add(parent, std::move(index), pos)};
        }
        // ordered_map::emplace looks for the key first, a linear search per member; key()
        // has already refused duplicates, so the member is appended directly.
        auto &members = static_cast<Json::object_t::Container &>(parent_node->get_ref<Json::object_t &>());
        members.emplace_back(key_, std::move(value));
        return {&members.back().second, positions_.add(parent, std::move(key_), pos, key_pos_)};
    }

    // The lexer has just read the closing quote; the opening one is the nearest quote before
    // it that is not escaped (preceded by an even run of backslashes).
    std::size_t string_start() const {
        for (std::size_t i = consumed_ - 1; i-- > 0;) {
            if (text_[i] != '"') continue;
            std::size_t slashes = 0;
            while (slashes < i && text_[i - 1 - slashes] == '\\') ++slashes;
            if (slashes % 2 == 0) return i;
        }
        return 0;
    }

    // The lexer reads one character past a number (unless the input ends there).
    std::size_t number_start() const {
        auto numeric = [](char c) {
            return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
        };
        std::size_t start = consumed_;
        if (start > 0 && !numeric(text_[start - 1])) --start;
        while (start > 0 && numeric(text_[start - 1])) --start;
        return start;
    }

    const std::string &text_;
    const std::string &path_;
    const std::size_t &consumed_;
    PositionMap &positions_;
    Locator locator_;
    std::vector<Open> stack_;
    std::string key_;
    SourcePos key_pos_;
};

// The schema walk. Each check names the key and what it accepts.
class Checker {
public:
    explicit Checker(Scene &scene) : s_(scene) {}

    void run() {
        const Json &doc = s_.document;
        if (!doc.is_object()) fail("", "a scene file must be a JSON object, got " + describe(doc));
        const Json *version = find(doc, "atoll_scene");
        const std::string readable = "this host reads version " + std::to_string(kFormatVersion);
        if (!version) fail("", "missing required key \"atoll_scene\" (the scene format version; " + readable + ")");
        if (!version->is_number_integer())
            fail("/atoll_scene", "\"atoll_scene\" must be an integer format version, got " + describe(*version));
        if (*version != kFormatVersion)
            fail("/atoll_scene", "scene format version " + version->dump() + " is not supported; " + readable);
        known_keys(doc, "", "at the top level", {"atoll_scene", "output", "time", "camera", "plugins", "presets"});

        if (const Json *output = find(doc, "output")) read_output(*output);
        if (const Json *time = find(doc, "time")) s_.time = number(*time, "/time", "time", "a number of seconds");
        if (const Json *camera = find(doc, "camera")) read_camera(*camera);
        const Json *plugins = find(doc, "plugins");
        if (!plugins)
            fail("", "missing required key \"plugins\" (an object mapping plugin names to "
                     "{\"enabled\": ..., \"params\": {...}}; may be empty)");
        read_plugins(*plugins);
        if (const Json *presets = find(doc, "presets")) read_presets(*presets);
    }

private:
    [[noreturn]] void fail(const std::string &pointer, const std::string &message) const {
        throw SceneError(s_.where(pointer) + ": " + message);
    }
    [[noreturn]] void fail_key(const std::string &pointer, const std::string &message) const {
        throw SceneError(s_.where_key(pointer) + ": " + message);
    }

    static const Json *find(const Json &object, const char *key) {
        const auto it = object.find(key);
        return it == object.end() ? nullptr : &*it;
    }
    static std::string child(const std::string &pointer, const std::string &key) {
        return pointer + "/" + pointer_escape(key);
    }

    void expect_object(const Json &value, const std::string &pointer, const std::string &what) const {
        if (!value.is_object()) fail(pointer, what + " must be an object, got " + describe(value));
    }

    void known_keys(const Json &object, const std::string &pointer, const std::string &context,
                    std::initializer_list<const char *> known) const {
        for (const auto &[key, value] : object.items()) {
            if (key.starts_with('_')) continue;
            bool found = false;
            for (const char *k : known) found = found || key == k;
            if (found) continue;
            std::string list;
            for (const char *k : known) list += (list.empty() ? "" : ", ") + std::string(k);
            fail_key(child(pointer, key), "unknown key " + json_quote(key) + " " + context + "; known keys: " + list);
        }
    }

    double number(const Json &value, const std::string &pointer, const std::string &key,
                  const std::string &expected) const {
        if (!value.is_number() || !std::isfinite(value.get<double>()))
            fail(pointer, json_quote(key) + " must be " + expected + ", got " + describe(value));
        return value.get<double>();
    }

    float single(const Json &value, const std::string &pointer, const std::string &key,
                 const std::string &expected) const {
        const double d = number(value, pointer, key, expected);
        if (std::abs(d) > FLT_MAX)
            fail(pointer,
                 json_quote(key) + " must be " + expected + " within single precision, got " + describe(value));
        return static_cast<float>(d);
    }

    // The keys' plugins and parameters are checked when a preset is applied, by the host that
    // knows them; here only the shape.
    void read_presets(const Json &presets) {
        expect_object(presets, "/presets", "\"presets\"");
        for (const auto &[name, values] : presets.items()) {
            if (name.starts_with('_')) continue;
            const std::string at = child("/presets", name);
            expect_object(values, at, "preset " + json_quote(name));
            Scene::Preset p{name, {}};
            for (const auto &[key, value] : values.items()) {
                if (key.starts_with('_')) continue;
                if (key.find('.') == std::string::npos)
                    fail_key(child(at, key),
                             "preset key " + json_quote(key) + " must name plugin.param or plugin.kind[entity].param");
                p.values.emplace_back(key, value);
            }
            s_.presets.push_back(std::move(p));
        }
    }

    void read_output(const Json &output) {
        expect_object(output, "/output", "\"output\"");
        known_keys(output, "/output", "in \"output\"", {"width", "height", "resource"});
        auto size = [&](const char *key, uint32_t &out) {
            const Json *v = find(output, key);
            if (!v) return;
            if (!v->is_number_integer() || *v < 1 || *v > kMaxOutputSize)
                fail(child("/output", key), json_quote(key) + " must be an integer in [1, " +
                                                std::to_string(kMaxOutputSize) + "], got " + describe(*v));
            out = v->get<uint32_t>();
        };
        size("width", s_.width);
        size("height", s_.height);
        if (const Json *resource = find(output, "resource")) {
            if (!resource->is_string() || resource->get_ref<const std::string &>().empty())
                fail("/output/resource",
                     "\"resource\" must be a non-empty resource name such as \"scene.color\", got " +
                         describe(*resource));
            s_.output = resource->get<std::string>();
        }
    }

    std::array<float, 3> vec3(const Json &value, const std::string &pointer, const std::string &key) const {
        const std::string expected = "an array of 3 numbers [x, y, z]";
        if (!value.is_array() || value.size() != 3)
            fail(pointer, json_quote(key) + " must be " + expected + ", got " + describe(value));
        std::array<float, 3> out{};
        for (std::size_t i = 0; i < 3; ++i) out[i] = single(value[i], pointer + "/" + std::to_string(i), key, expected);
        return out;
    }

    void read_camera(const Json &camera) {
        expect_object(camera, "/camera", "\"camera\"");
        known_keys(camera, "/camera", "in \"camera\"",
                   {"position", "target", "up", "fov_y_degrees", "near", "far", "path"});
        Camera &c = s_.camera;
        auto field = [&](const char *key) { return find(camera, key); };
        auto at = [](const char *key) { return std::string("/camera/") + key; };
        if (const Json *path = field("path")) {
            // Two sources of one pose would leave a reader guessing which one renders.
            for (const char *key : {"position", "target"})
                if (field(key))
                    fail_key(at(key), json_quote(key) + " and \"path\" both set the camera's pose; remove " +
                                          json_quote(key) + " (the path's first key is the pose at its start)");
            read_path(*path);
            c.position = c.path.keys.front().position;
            c.target = c.path.keys.front().target;
        }
        if (const Json *v = field("position")) c.position = vec3(*v, at("position"), "position");
        if (const Json *v = field("target")) c.target = vec3(*v, at("target"), "target");
        if (const Json *v = field("up")) c.up = vec3(*v, at("up"), "up");
        if (const Json *v = field("fov_y_degrees")) {
            const std::string expected = "a number in (0, 180)";
            c.fov_y_degrees = single(*v, at("fov_y_degrees"), "fov_y_degrees", expected);
            if (!(c.fov_y_degrees > 0 && c.fov_y_degrees < 180)) // as stored, after rounding
                fail(at("fov_y_degrees"), "\"fov_y_degrees\" must be " + expected + ", got " + describe(*v));
        }
        if (const Json *v = field("near")) {
            c.near_plane = single(*v, at("near"), "near", "a number > 0");
            if (!(c.near_plane > 0)) fail(at("near"), "\"near\" must be a number > 0, got " + describe(*v));
        }
        if (const Json *v = field("far")) {
            c.far_plane = single(*v, at("far"), "far", "a number");
            if (!(c.far_plane > c.near_plane))
                fail(at("far"),
                     "\"far\" must be greater than \"near\" (" + show(c.near_plane) + "), got " + describe(*v));
        } else if (!(c.far_plane > c.near_plane)) {
            fail(at("near"), "\"near\" must be less than \"far\" (" + show(c.far_plane) + " when not given), got " +
                                 show(c.near_plane));
        }

        if (field("path")) {
            // Each key is a pose the camera takes; poses between keys get a finite basis from
            // make_camera even where the interpolated view degenerates.
            for (size_t i = 0; i < c.path.keys.size(); ++i) {
                const auto &key = c.path.keys[i];
                const std::string k = "/camera/path/keys/" + std::to_string(i);
                check_view(key.position, key.target, c.up, k + "/target", field("up") ? at("up") : k + "/target",
                           " of key " + std::to_string(i));
            }
        } else {
            check_view(c.position, c.target, c.up, at(field("target") ? "target" : "position"), at("up"), "");
        }
    }

    // No view matrix exists for a zero view direction or an up vector along it.
    void check_view(const std::array<float, 3> &position, const std::array<float, 3> &target,
                    const std::array<float, 3> &up, const std::string &target_at, const std::string &up_at,
                    const std::string &which) const {
        double d[3], u[3];
        for (int i = 0; i < 3; ++i) {
            d[i] = double(target[i]) - position[i];
            u[i] = up[i];
        }
        const double cross[3] = {u[1] * d[2] - u[2] * d[1], u[2] * d[0] - u[0] * d[2], u[0] * d[1] - u[1] * d[0]};
        auto length = [](const double *x) { return std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); };
        if (length(d) == 0) fail(target_at, "\"target\"" + which + " must differ from \"position\"");
        if (length(u) == 0 || length(cross) <= 1e-6 * length(u) * length(d))
            fail(up_at, "\"up\" must be non-zero and not parallel to the view direction "
                        "(target - position" +
                            which + ")");
    }

    void read_path(const Json &path) {
        const std::string at = "/camera/path";
        expect_object(path, at, "\"path\"");
        known_keys(path, at, "in \"path\"", {"keys", "interpolation", "loop"});
        CameraPath &p = s_.camera.path;
        if (const Json *v = find(path, "interpolation")) {
            if (*v == "catmull_rom") p.interpolation = Interpolation::catmull_rom;
            else if (*v == "linear") p.interpolation = Interpolation::linear;
            else
                fail(at + "/interpolation",
                     "\"interpolation\" must be \"catmull_rom\" or \"linear\", got " + describe(*v));
        }
        if (const Json *v = find(path, "loop")) {
            if (!v->is_boolean()) fail(at + "/loop", "\"loop\" must be true or false, got " + describe(*v));
            p.loop = v->get<bool>();
        }
        const Json *keys = find(path, "keys");
        const std::string shape = "an array of at least 2 keys {\"time\": seconds, \"position\": [x, y, z], "
                                  "\"target\": [x, y, z]} in increasing time";
        if (!keys) fail(at, "missing required key \"keys\" in \"path\" (" + shape + ")");
        if (!keys->is_array() || keys->size() < 2)
            fail(at + "/keys", "\"keys\" must be " + shape + ", got " + describe(*keys));
        for (size_t i = 0; i < keys->size(); ++i) {
            const Json &key = (*keys)[i];
            const std::string k = at + "/keys/" + std::to_string(i);
            const std::string what = "key " + std::to_string(i) + " of \"path\"";
            expect_object(key, k, what);
            known_keys(key, k, "in " + what, {"time", "position", "target"});
            CameraKey out;
            for (const char *required : {"time", "position", "target"})
                if (!find(key, required))
                    fail(k, what + " lacks " + json_quote(required) + " (each key has time, position and target)");
            out.time = number(key["time"], k + "/time", "time", "a number of seconds");
            if (i > 0 && !(out.time > p.keys.back().time))
                fail(k + "/time", "\"time\" of " + what + " must be greater than the previous key's (" +
                                      describe((*keys)[i - 1]["time"]) + "), got " + describe(key["time"]) +
                                      "; list the keys in increasing time");
            out.position = vec3(key["position"], k + "/position", "position");
            out.target = vec3(key["target"], k + "/target", "target");
            p.keys.push_back(out);
        }
        // A loop that did not close would jump from the last pose to the first each period.
        const auto &first = p.keys.front(), &last = p.keys.back();
        if (p.loop && (first.position != last.position || first.target != last.target))
            fail(at + "/keys/" + std::to_string(keys->size() - 1),
                 "with \"loop\": true the last key must repeat the first key's position "
                 "and target, so the loop closes; copy them or set \"loop\": false");
    }

    void read_plugins(const Json &plugins) {
        expect_object(plugins, "/plugins", "\"plugins\"");
        for (const auto &[name, entry] : plugins.items()) {
            if (name.starts_with('_')) continue;
            const std::string at = child("/plugins", name);
            if (name.empty()) fail_key(at, "a plugin name must not be empty");
            // Refused here, before any host sees it: the id becomes a file name.
            if (std::string why = plugin::id_violation(name); !why.empty()) fail_key(at, why);
            const std::string what = "plugin " + json_quote(name);
            expect_object(entry, at, what);
            known_keys(entry, at, "in " + what, {"enabled", "params", "entities"});
            PluginEntry plugin;
            plugin.name = name;
            if (const Json *enabled = find(entry, "enabled")) {
                if (!enabled->is_boolean())
                    fail(at + "/enabled", "\"enabled\" must be true or false, got " + describe(*enabled));
                plugin.enabled = enabled->get<bool>();
            }
            if (const Json *params = find(entry, "params")) {
                expect_object(*params, at + "/params", "\"params\" of " + what);
                // The parser refused duplicate keys, so members go straight to the end:
                // ordered_json's operator[] would search the earlier ones each time.
                auto &members = static_cast<Json::object_t::Container &>(plugin.params.get_ref<Json::object_t &>());
                for (const auto &[param, value] : params->items())
                    if (!param.starts_with('_')) members.emplace_back(param, value);
            }
            // The kinds and their schemas are the plugin's, so the host checks the lists; the
            // shape every list shares is checked here.
            if (const Json *entities = find(entry, "entities")) {
                expect_object(*entities, at + "/entities", "\"entities\" of " + what);
                for (const auto &[kind, list] : entities->items()) {
                    if (kind.starts_with('_')) continue;
                    const std::string list_at = child(at + "/entities", kind);
                    if (!list.is_array())
                        fail(list_at, "entity kind " + json_quote(kind) + " must list its entities, " +
                                          "[{\"name\": \"...\", ...}], got " + describe(list));
                    for (size_t k = 0; k < list.size(); ++k) {
                        const std::string item_at = list_at + "/" + std::to_string(k);
                        expect_object(list[k], item_at, "entity " + std::to_string(k) + " of " + json_quote(kind));
                        const Json *entity_name = find(list[k], "name");
                        if (!entity_name || !entity_name->is_string())
                            fail(item_at, "entity " + std::to_string(k) + " of " + json_quote(kind) +
                                              " needs a \"name\" string, unique within its kind");
                    }
                    plugin.entities[kind] = list;
                }
            }
            s_.plugins.push_back(std::move(plugin));
        }
    }

    Scene &s_;
};

} // namespace

PositionMap::Id PositionMap::add(Id parent, std::string token, SourcePos value, SourcePos key) {
    const Id id = static_cast<Id>(entries_.size());
    entries_.push_back({value, key});
    if (id > 0) children_.emplace(std::to_string(parent) + "/" + std::move(token), id);
    return id;
}

const PositionMap::Entry *PositionMap::find(Id parent, const std::string &token) const {
    const auto it = children_.find(std::to_string(parent) + "/" + token);
    return it == children_.end() ? nullptr : &entries_[it->second];
}

// Walks `pointer` ("/a/b~1c/0") down from the root as far as it is recorded; `complete` says
// whether every token was found.
const PositionMap::Entry &PositionMap::resolve(const std::string &pointer, bool &complete) const {
    Id id = 0;
    complete = true;
    for (std::size_t i = 0; i < pointer.size() && pointer[i] == '/';) {
        std::string token = std::to_string(id) + "/";
        for (++i; i < pointer.size() && pointer[i] != '/'; ++i) {
            if (pointer[i] == '~' && i + 1 < pointer.size() && (pointer[i + 1] == '0' || pointer[i + 1] == '1'))
                token += pointer[++i] == '0' ? '~' : '/';
            else token += pointer[i];
        }
        const auto it = children_.find(token);
        if (it == children_.end()) {
            complete = false;
            break;
        }
        id = it->second;
    }
    return entries_[id];
}

SourcePos PositionMap::at(const std::string &pointer) const {
    if (entries_.empty()) return {};
    bool complete;
    return resolve(pointer, complete).value;
}

SourcePos PositionMap::key_at(const std::string &pointer) const {
    if (entries_.empty()) return {};
    bool complete;
    const Entry &e = resolve(pointer, complete);
    return complete && e.key.line != 0 ? e.key : e.value;
}

std::string Scene::where(const std::string &pointer) const { return format_where(path, positions.at(pointer)); }

std::string Scene::where_key(const std::string &pointer) const { return format_where(path, positions.key_at(pointer)); }

std::string pointer_escape(const std::string &key) {
    std::string out;
    out.reserve(key.size());
    for (const char c : key) {
        if (c == '~') out += "~0";
        else if (c == '/') out += "~1";
        else out += c;
    }
    return out;
}

namespace {
SceneError too_large(const std::string &path, const std::string &bytes) {
    return SceneError(path + ":1:1: scene file of " + bytes + " bytes is over the limit of " +
                      std::to_string(kMaxSceneBytes >> 20) +
                      " MiB; a scene holds settings, so keep large data (heightmaps, meshes) in "
                      "the files it names");
}
} // namespace

Scene parse_scene(const std::string &text, const std::string &path_for_messages) {
    if (text.size() > kMaxSceneBytes) throw too_large(path_for_messages, std::to_string(text.size()));
    Scene scene;
    scene.path = path_for_messages;
    std::size_t consumed = 0;
    Builder builder(text, scene.path, consumed, scene.positions);
    Json::sax_parse(CountingIterator(text.data(), 0, &consumed), CountingIterator(text.data(), text.size(), nullptr),
                    &builder);
    scene.document = std::move(builder.root);
    Checker(scene).run();
    return scene;
}

Scene load_scene_file(const std::string &path) {
    // stdio rather than iostreams: it reliably leaves the reason in errno.
    auto fail = [&](int err) {
        return SceneError(path + ": cannot read scene file: " + std::generic_category().message(err));
    };
    struct Close {
        void operator()(std::FILE *f) const { std::fclose(f); }
    };
    const std::unique_ptr<std::FILE, Close> file(std::fopen(path.c_str(), "rb"));
    if (!file) throw fail(errno);
    struct stat info;
    if (fstat(fileno(file.get()), &info) != 0) throw fail(errno);
    if (S_ISREG(info.st_mode) && std::uintmax_t(info.st_size) > kMaxSceneBytes)
        throw too_large(path, std::to_string(info.st_size));
    // A pipe or a file still growing has no size to check first: stop one byte past the limit.
    std::string text;
    char buffer[65536];
    std::size_t n;
    while (text.size() <= kMaxSceneBytes && (n = std::fread(buffer, 1, sizeof buffer, file.get())) > 0)
        text.append(buffer, n);
    if (std::ferror(file.get())) throw fail(errno);
    if (text.size() > kMaxSceneBytes) throw too_large(path, "more than " + std::to_string(kMaxSceneBytes));
    return parse_scene(text, path);
}

} // namespace atl::scene
