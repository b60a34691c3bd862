#include "scene/scene_save.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fcntl.h>
#include <iterator>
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
    for (const auto &param : p.params)
        non_default = non_default || !is_default(param);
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
        put(cam, key, tidy(v), v != dflt, [&](const Json &old) {
            return !old.is_number() || static_cast<float>(old.get<double>()) != v;
        });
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

} // namespace atl::scene
