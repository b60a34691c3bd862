#include "scene/scene_save.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fcntl.h>
#include <iterator>
#include <stdexcept>
#include <unistd.h>

namespace atl::scene {
namespace {
namespace fs = std::filesystem;

// The shortest decimal that reads back as the same float, so 0.1f is saved as 0.1 and not
// 0.10000000149011612.
double tidy(float x) {
    char buffer[32];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
    *r.ptr = '\0';
    return std::strtod(buffer, nullptr);
}

Json vec3(const std::array<float, 3> &v) { return Json::array({tidy(v[0]), tidy(v[1]), tidy(v[2])}); }

bool same_value(const params::ParamDecl &d, const atoll_value &a, const atoll_value &b) {
    switch (d.type) {
    case ATOLL_PARAM_FLOAT: return a.f == b.f;
    case ATOLL_PARAM_INT:
    case ATOLL_PARAM_BOOL:
    case ATOLL_PARAM_ENUM: return a.i == b.i;
    default: return a.v[0] == b.v[0] && a.v[1] == b.v[1] && a.v[2] == b.v[2];
    }
}

bool is_default(const ParamState &p) {
    if (p.decl->type == ATOLL_PARAM_STRING) return p.text == p.decl->default_string;
    return same_value(*p.decl, p.value, p.decl->default_value);
}

Json json_of(const ParamState &p) {
    return p.decl->type == ATOLL_PARAM_STRING ? Json(p.text) : params::to_json(*p.decl, p.value);
}

// Whether the file's value `old` reads as something else than the state.
bool differs(const ParamState &p, const Json &old) {
    if (p.decl->type == ATOLL_PARAM_STRING) return !old.is_string() || old.get<std::string>() != p.text;
    return !same_value(*p.decl, params::from_json(*p.decl, old), p.value);
}

// Replaces object[key] when `differs(old)`, appends it when absent and `add` is true.
template <class Differs>
void put(Json &object, const std::string &key, const Json &value, bool add, Differs differs) {
    const auto it = object.find(key);
    if (it == object.end()) {
        if (add) object[key] = value;
    } else if (differs(*it)) {
        *it = value;
    }
}

// Puts the parameter into `object` under the rules of merge_state.
void merge_param(Json &object, const ParamState &param) {
    put(object, param.decl->name, json_of(param), !is_default(param), [&](const Json &old) {
        try {
            return differs(param, old);
        } catch (const std::exception &) {
            return true; // an invalid old value is replaced by the valid current one
        }
    });
}

bool has_entities(const PluginState &p) {
    return std::any_of(p.kinds.begin(), p.kinds.end(), [](const KindState &k) { return !k.entities.empty(); });
}

// The object of `list` named `name`, or null.
const Json *find_entity(const Json &list, const std::string &name) {
    if (name.empty()) return nullptr;
    for (const auto &item : list)
        if (item.is_object() && item.contains("name") && item["name"] == name) return &item;
    return nullptr;
}

Json entity_object(const Json &list, const EntityState &e) {
    Json object;
    if (const Json *old = find_entity(list, e.loaded_name)) {
        object = *old;
        if (object["name"] != e.name) object["name"] = e.name;
    } else {
        object = Json::object({{"name", e.name}});
    }
    for (const auto &value : e.values) merge_param(object, value);
    return object;
}

void merge_entities(Json &entry, const PluginState &p) {
    if (!entry.contains("entities")) {
        if (!has_entities(p)) return;
        entry["entities"] = Json::object();
    }
    Json &kinds = entry["entities"];
    if (!kinds.is_object()) return;
    for (const auto &k : p.kinds) {
        if (!kinds.contains(k.name)) {
            if (k.entities.empty()) continue;
            kinds[k.name] = Json::array();
        }
        Json &list = kinds[k.name];
        if (!list.is_array()) continue;
        Json rebuilt = Json::array();
        for (const auto &e : k.entities) rebuilt.push_back(entity_object(list, e));
        list = std::move(rebuilt);
    }
}

void merge_plugin(Json &plugins, const PluginState &p) {
    bool non_default = !p.enabled || has_entities(p);
    for (const auto &param : p.params) non_default = non_default || !is_default(param);
    if (!plugins.contains(p.name)) {
        if (!non_default) return;
        plugins[p.name] = Json::object();
    }
    Json &entry = plugins[p.name];
    if (!entry.is_object()) return; // not ours to repair: parse_scene refuses such a file
    if (entry.contains("enabled") || !p.enabled) entry["enabled"] = p.enabled;
    for (const auto &param : p.params) {
        if (!entry.contains("params")) {
            if (is_default(param)) continue;
            entry["params"] = Json::object();
        }
        Json &params = entry["params"];
        if (params.is_object()) merge_param(params, param);
    }
    merge_entities(entry, p);
}

void merge_camera(Json &doc, const Camera &c) {
    const Camera defaults;
    if (!doc.contains("camera")) doc["camera"] = Json::object();
    Json &cam = doc["camera"];
    if (!cam.is_object()) return;
    auto three = [&](const char *key, const std::array<float, 3> &v, const std::array<float, 3> &dflt) {
        put(cam, key, vec3(v), v != dflt, [&](const Json &old) {
            if (!old.is_array() || old.size() != 3) return true;
            for (size_t k = 0; k < 3; ++k)
                if (!old[k].is_number() || static_cast<float>(old[k].get<double>()) != v[k]) return true;
            return false;
        });
    };
    auto one = [&](const char *key, float v, float dflt) {
        put(cam, key, tidy(v), v != dflt,
            [&](const Json &old) { return !old.is_number() || static_cast<float>(old.get<double>()) != v; });
    };
    // The path is edited in the file, not in the host, so the file's path stays as written; a
    // camera that left its path (the viewer's camera taken over) writes its pose instead.
    if (c.path.empty()) {
        if (cam.contains("path")) {
            cam.erase("path");
            cam["position"] = vec3(c.position);
            cam["target"] = vec3(c.target);
        }
        three("position", c.position, defaults.position);
        three("target", c.target, defaults.target);
    }
    three("up", c.up, defaults.up);
    one("fov_y_degrees", c.fov_y_degrees, defaults.fov_y_degrees);
    one("near", c.near_plane, defaults.near_plane);
    one("far", c.far_plane, defaults.far_plane);
}

} // namespace

Json merge_state(const Json &document, const SceneState &state) {
    Json doc = document;
    if (!doc.is_object()) doc = Json::object();
    if (state.camera) merge_camera(doc, *state.camera);
    if (!doc.contains("plugins") || !doc["plugins"].is_object()) doc["plugins"] = Json::object();
    for (const auto &p : state.plugins) merge_plugin(doc["plugins"], p);
    return doc;
}

namespace {
// Objects one key a line; arrays of numbers, strings and booleans on one line ([0, 2, 10]), as
// people write vectors and colours; arrays holding objects or arrays one element a line.
void dump_value(std::string &out, const Json &value, int indent) {
    const bool container = value.is_object() || value.is_array();
    if (!container || value.empty()) {
        out += value.dump(-1, ' ', false, Json::error_handler_t::replace);
        return;
    }
    const bool inline_array =
        value.is_array() && std::none_of(value.begin(), value.end(), [](const Json &v) { return v.is_structured(); });
    if (inline_array) {
        out += '[';
        for (size_t k = 0; k < value.size(); ++k) {
            if (k) out += ", ";
            dump_value(out, value[k], indent);
        }
        out += ']';
        return;
    }
    const std::string pad(static_cast<size_t>(indent + 2), ' ');
    out += value.is_object() ? "{\n" : "[\n";
    for (auto it = value.begin(); it != value.end(); ++it) {
        out += pad;
        if (value.is_object()) out += Json(it.key()).dump(-1, ' ', false, Json::error_handler_t::replace) + ": ";
        dump_value(out, *it, indent + 2);
        out += std::next(it) != value.end() ? ",\n" : "\n";
    }
    out += std::string(static_cast<size_t>(indent), ' ') + (value.is_object() ? "}" : "]");
}
} // namespace

std::string dump_scene(const Json &document) {
    std::string out;
    dump_value(out, document, 0);
    return out + "\n";
}

void write_scene_file(const std::string &path, const std::string &text) {
    std::error_code ec;
    fs::path target = path;
    if (fs::is_symlink(target, ec)) target = fs::canonical(target, ec);
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    const fs::path temp = folder / ("." + target.filename().string() + ".tmp-" + std::to_string(getpid()));
    auto fail = [&](const std::string &why) {
        fs::remove(temp, ec);
        return SceneError(path + ": cannot save the scene: " + why +
                          "; the file was left as it was (check the folder exists and is writable)");
    };
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw fail("cannot create " + temp.string() + ": " + std::strerror(errno));
    size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            const int e = errno;
            ::close(fd);
            throw fail("writing " + temp.string() + " failed: " + std::strerror(e));
        }
        done += static_cast<size_t>(n);
    }
    // Flushed before the rename, or a crash could leave the new name pointing at no data.
    const bool synced = ::fsync(fd) == 0;
    const int sync_error = errno;
    if (::close(fd) != 0 || !synced)
        throw fail("flushing " + temp.string() + " failed: " + std::strerror(synced ? errno : sync_error));
    if (const auto status = fs::status(target, ec); !ec && fs::exists(status))
        fs::permissions(temp, status.permissions(), ec);
    fs::rename(temp, target, ec);
    if (ec) throw fail("renaming " + temp.string() + " over it failed: " + ec.message());
}

namespace {

// Where each value of a JSON text is: [begin, end) of the value, and for an object's members
// where the key begins. Built by a small reader of the strict JSON scene files are.
struct Span {
    size_t begin = 0, end = 0;
    std::vector<size_t> key_begins; // objects: one per member, in order
    std::vector<Span> children;     // object members' values, or array elements, in order
};

class SpanReader {
public:
    explicit SpanReader(const std::string &text) : t_(text) {}
    Span document() {
        Span s = value();
        skip();
        if (at_ != t_.size()) throw std::runtime_error("text after the document");
        return s;
    }

private:
    void skip() {
        while (at_ < t_.size() && (t_[at_] == ' ' || t_[at_] == '\t' || t_[at_] == '\n' || t_[at_] == '\r')) ++at_;
    }
    char peek() {
        skip();
        if (at_ >= t_.size()) throw std::runtime_error("unexpected end");
        return t_[at_];
    }
    void expect(char c) {
        if (peek() != c) throw std::runtime_error(std::string("expected ") + c);
        ++at_;
    }
    void string() {
        expect('"');
        while (at_ < t_.size() && t_[at_] != '"') at_ += t_[at_] == '\\' ? 2 : 1;
        if (at_ >= t_.size()) throw std::runtime_error("unterminated string");
        ++at_;
    }
    Span value() {
        Span s;
        const char c = peek();
        s.begin = at_;
        if (c == '{' || c == '[') {
            ++at_;
            const char close = c == '{' ? '}' : ']';
            if (peek() != close) {
                for (;;) {
                    if (c == '{') {
                        s.key_begins.push_back((skip(), at_));
                        string();
                        expect(':');
                    }
                    s.children.push_back(value());
                    if (peek() == ',') {
                        ++at_;
                        continue;
                    }
                    break;
                }
            }
            expect(close);
        } else if (c == '"') {
            string();
        } else {
            while (at_ < t_.size() && std::strchr(",]} \t\r\n", t_[at_]) == nullptr) ++at_;
        }
        s.end = at_;
        return s;
    }

    const std::string &t_;
    size_t at_ = 0;
};

// A value on one line, the way a one-line object or vector of the file is written.
std::string one_line(const Json &value) {
    if (!value.is_structured() || value.empty()) return value.dump(-1, ' ', false, Json::error_handler_t::replace);
    std::string out = value.is_object() ? "{" : "[";
    for (auto it = value.begin(); it != value.end(); ++it) {
        if (it != value.begin()) out += ", ";
        if (value.is_object()) out += Json(it.key()).dump(-1, ' ', false, Json::error_handler_t::replace) + ": ";
        out += one_line(*it);
    }
    return out + (value.is_object() ? "}" : "]");
}

// Replacements of [begin, end) of the original text, none overlapping.
struct Edit {
    size_t begin, end;
    std::string text;
};

class Patcher {
public:
    Patcher(const std::string &text, std::vector<Edit> &edits) : t_(text), edits_(edits) {}

    void diff(const Json &old, const Json &now, const Span &s) {
        if (old == now) return;
        if (old.is_object() && now.is_object() && !old.empty() && keys_kept_in_order(old, now))
            return object(old, now, s);
        if (old.is_array() && now.is_array() && !old.empty() && !now.empty()) return array(old, now, s);
        edits_.push_back({s.begin, s.end, written(now, s)});
    }

private:
    // `value` written like the text at `model`: on one line where that is, else one key or
    // element a line at its indentation.
    std::string written(const Json &value, const Span &model) const {
        if (t_.find('\n', model.begin) >= model.end) return one_line(value);
        std::string out;
        dump_value(out, value, static_cast<int>(column(model.begin)));
        return out;
    }
    size_t column(size_t at) const {
        const size_t line = t_.rfind('\n', at == 0 ? 0 : at - 1);
        const size_t start = line == std::string::npos ? 0 : line + 1;
        const size_t text = t_.find_first_not_of(' ', start);
        return text == std::string::npos ? 0 : text - start;
    }
    // What separates two members or elements of the container: ",\n" plus the indentation of
    // its first one, or ", " when it is written on one line.
    std::string separator(size_t container_begin, size_t first_child) const {
        if (t_.find('\n', container_begin) > first_child) return ", ";
        return ",\n" + std::string(column(first_child), ' ');
    }

    // The keys both have are in the same order (merge_state keeps the file's order and appends).
    static bool keys_kept_in_order(const Json &old, const Json &now) {
        auto o = old.begin();
        for (auto n = now.begin(); n != now.end(); ++n) {
            if (!old.contains(n.key())) continue;
            while (o != old.end() && !now.contains(o.key())) ++o;
            if (o == old.end() || o.key() != n.key()) return false;
            ++o;
        }
        return true;
    }

    void object(const Json &old, const Json &now, const Span &s) {
        std::vector<bool> kept;
        for (auto it = old.begin(); it != old.end(); ++it) kept.push_back(now.contains(it.key()));
        const size_t first = static_cast<size_t>(std::find(kept.begin(), kept.end(), true) - kept.begin());
        if (first == kept.size()) {
            edits_.push_back({s.begin, s.end, written(now, s)}); // nothing kept: written anew
            return;
        }
        size_t k = 0, last = first;
        for (auto it = old.begin(); it != old.end(); ++it, ++k) {
            if (kept[k]) {
                diff(*it, now.at(it.key()), s.children[k]);
                last = k;
            } else if (k > first) {
                edits_.push_back({s.children[k - 1].end, s.children[k].end, ""}); // with the separator before it
            }
        }
        if (first > 0) edits_.push_back({s.key_begins[0], s.key_begins[first], ""}); // and the separators after them
        const std::string sep = separator(s.begin, s.key_begins[first]);
        std::string added;
        for (auto it = now.begin(); it != now.end(); ++it)
            if (!old.contains(it.key()))
                added += sep + Json(it.key()).dump(-1, ' ', false, Json::error_handler_t::replace) + ": " +
                         written(*it, s.children[first]);
        if (!added.empty()) edits_.push_back({s.children[last].end, s.children[last].end, added});
    }

    // What pairs an old element with a new one: an entity's name, else the whole value.
    static std::string identity(const Json &e) {
        if (e.is_object() && e.contains("name") && e["name"].is_string()) return "name " + e["name"].get<std::string>();
        return e.dump();
    }
    static bool named(const Json &list) {
        return std::any_of(list.begin(), list.end(), [](const Json &e) { return e.is_object() && e.contains("name"); });
    }

    // Vectors change element by element; lists of entities keep the entities both have (paired
    // by name, in order, and diffed), drop the others and insert the new ones beside their
    // neighbours.
    void array(const Json &old, const Json &now, const Span &s) {
        if (old.size() == now.size() && !named(old) && !named(now)) {
            for (size_t k = 0; k < old.size(); ++k) diff(old[k], now[k], s.children[k]);
            return;
        }
        constexpr size_t none = std::string::npos;
        std::vector<size_t> partner(now.size(), none); // old index of each new element
        std::vector<bool> kept(old.size(), false);
        for (size_t i = 0, j = 0; i < now.size(); ++i) {
            const std::string id = identity(now[i]);
            for (size_t m = j; m < old.size(); ++m)
                if (identity(old[m]) == id) {
                    partner[i] = m, kept[m] = true, j = m + 1;
                    break;
                }
        }
        const size_t first = static_cast<size_t>(std::find(kept.begin(), kept.end(), true) - kept.begin());
        if (first == kept.size()) {
            edits_.push_back({s.begin, s.end, written(now, s)}); // nothing kept: written anew
            return;
        }
        for (size_t k = 0; k < old.size(); ++k)
            if (!kept[k] && k > first) edits_.push_back({s.children[k - 1].end, s.children[k].end, ""});
        if (first > 0) edits_.push_back({s.children[0].begin, s.children[first].begin, ""});
        const std::string sep = separator(s.begin, s.children[first].begin);
        std::string leading; // new elements before the first kept one
        size_t anchor = none;
        std::string after;
        auto flush = [&] {
            if (anchor != none && !after.empty())
                edits_.push_back({s.children[anchor].end, s.children[anchor].end, after});
            after.clear();
        };
        for (size_t i = 0; i < now.size(); ++i) {
            if (partner[i] != none) {
                diff(old[partner[i]], now[i], s.children[partner[i]]);
                flush();
                anchor = partner[i];
            } else if (anchor == none) {
                leading += written(now[i], s.children[first]) + sep;
            } else {
                after += sep + written(now[i], s.children[first]);
            }
        }
        flush();
        if (!leading.empty()) edits_.push_back({s.children[first].begin, s.children[first].begin, leading});
    }

    const std::string &t_;
    std::vector<Edit> &edits_;
};

} // namespace

std::string save_text(const std::string &original_text, const Json &original, const Json &merged) {
    try {
        if (Json::parse(original_text) != original) return dump_scene(merged); // not the text it came from
        const Span root = SpanReader(original_text).document();
        std::vector<Edit> edits;
        Patcher(original_text, edits).diff(original, merged, root);
        // From the end, so earlier offsets hold; at one place a removal before an insertion.
        std::sort(edits.begin(), edits.end(),
                  [](const Edit &a, const Edit &b) { return a.begin != b.begin ? a.begin > b.begin : a.end > b.end; });
        std::string out = original_text;
        for (const auto &e : edits) out.replace(e.begin, e.end - e.begin, e.text);
        if (Json::parse(out) == merged) return out;
    } catch (const std::exception &) {
        // A text the reader does not follow: the whole file is written.
    }
    return dump_scene(merged);
}

} // namespace atl::scene
