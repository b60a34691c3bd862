#include "metrics/harness.hpp"

#include <array>
#include <cmath>
#include <set>

namespace atl::metrics {
namespace {

using Json = nlohmann::ordered_json;

std::string_view trim(std::string_view s) {
    const auto first = s.find_first_not_of(" \t");
    if (first == std::string_view::npos) return {};
    return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

bool valid_name(const std::string &name) {
    if (name.empty() || name[0] < 'a' || name[0] > 'z') return false;
    for (char c : name)
        if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
    return true;
}

std::array<float, 3> vec3_of(const Json &v, const std::string &where) {
    if (!v.is_array() || v.size() != 3)
        throw HarnessError(where + " must be an array of 3 numbers, got " + v.dump());
    std::array<float, 3> out{};
    for (size_t k = 0; k < 3; ++k) {
        if (!v[k].is_number() || !std::isfinite(v[k].get<double>()))
            throw HarnessError(where + "[" + std::to_string(k) + "] must be a finite number, got " + v[k].dump());
        out[k] = v[k].get<float>();
    }
    return out;
}

float number_of(const Json &v, const std::string &where) {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
        throw HarnessError(where + " must be a finite number, got " + v.dump());
    return v.get<float>();
}

} // namespace

KnobSpec parse_knob(std::string_view text) {
    const std::string syntax = "; write --knob plugin.param=v1,v2,... and mark at most one value "
                               "as the reference with ref:, e.g. --knob sky.resolution_scale=ref:1,0.5,0.25";
    const auto eq = text.find('=');
    const auto dot = text.substr(0, eq).rfind('.');
    if (eq == std::string_view::npos || dot == std::string_view::npos || dot == 0 || dot + 1 == eq)
        throw HarnessError("--knob '" + std::string(text) + "' does not name plugin.param=values" + syntax);
    KnobSpec k;
    k.plugin = std::string(trim(text.substr(0, dot)));
    k.param = std::string(trim(text.substr(dot + 1, eq - dot - 1)));
    std::string_view rest = text.substr(eq + 1);
    std::set<std::string> seen;
    while (true) {
        const auto comma = rest.find(',');
        std::string_view value = trim(rest.substr(0, comma));
        if (value.starts_with("ref:")) {
            if (k.reference)
                throw HarnessError("--knob " + k.full_name() + ": more than one value is marked ref:" + syntax);
            k.reference = k.values.size();
            value = trim(value.substr(4));
        }
        if (value.empty()) throw HarnessError("--knob " + k.full_name() + ": an empty value in the list" + syntax);
        if (!seen.insert(std::string(value)).second)
            throw HarnessError("--knob " + k.full_name() + ": the value '" + std::string(value) + "' is listed twice");
        k.values.emplace_back(value);
        if (comma == std::string_view::npos) break;
        rest = rest.substr(comma + 1);
    }
    return k;
}

std::vector<std::vector<size_t>> cartesian(const std::vector<size_t> &counts) {
    std::vector<std::vector<size_t>> out;
    for (size_t c : counts)
        if (c == 0) return out;
    std::vector<size_t> index(counts.size(), 0);
    while (true) {
        out.push_back(index);
        size_t axis = counts.size();
        while (axis > 0 && ++index[axis - 1] == counts[axis - 1]) index[--axis] = 0;
        if (axis == 0) return out;
    }
}

std::vector<StressCase> parse_stress_file(const std::string &text, const std::string &path,
                                          const std::string &plugin, const scene::Camera &scene_camera) {
    Json doc;
    try {
        doc = Json::parse(text);
    } catch (const Json::parse_error &e) {
        throw HarnessError(path + ": not valid JSON (" + e.what() + "); fix the file");
    }
    const std::set<std::string> top_keys = {"atoll_stress", "bound", "cases"};
    if (!doc.is_object() || doc.value("atoll_stress", 0) != 1)
        throw HarnessError(path + ": expected an object with \"atoll_stress\": 1 (the format version)");
    for (const auto &[key, _] : doc.items())
        if (!top_keys.count(key) && !key.starts_with("_"))
            throw HarnessError(path + ": unknown key '" + key + "'; known: atoll_stress, bound, cases (and _comments)");
    if (!doc.contains("bound"))
        throw HarnessError(path + ": \"bound\" is missing: declare the largest |value| a valid output may hold");
    const double file_bound = number_of(doc["bound"], path + ": bound");
    if (!doc.contains("cases") || !doc["cases"].is_array())
        throw HarnessError(path + ": \"cases\" must be an array of case objects");

    const std::set<std::string> case_keys = {"name",   "about",  "set",   "expect", "message", "size",
                                             "camera", "bound", "every", "add",    "alone"};
    std::vector<StressCase> out;
    std::set<std::string> names;
    for (size_t k = 0; k < doc["cases"].size(); ++k) {
        const Json &c = doc["cases"][k];
        std::string where = path + ": cases[" + std::to_string(k) + "]";
        if (!c.is_object() || !c.contains("name") || !c["name"].is_string())
            throw HarnessError(where + ": a case must be an object with a \"name\" string");
        StressCase s;
        s.plugin = plugin;
        s.name = c["name"].get<std::string>();
        where += " (" + s.name + ")";
        if (!valid_name(s.name)) throw HarnessError(where + ": a case name must match [a-z][a-z0-9_]*");
        if (!names.insert(s.name).second) throw HarnessError(where + ": a second case of this name; rename one");
        for (const auto &[key, _] : c.items())
            if (!case_keys.count(key) && !key.starts_with("_"))
                throw HarnessError(where + ": unknown key '" + key +
                                   "'; known: name, about, set, every, add, alone, expect, message, size, "
                                   "camera, bound");
        s.about = c.value("about", "");
        if (c.contains("set")) {
            if (!c["set"].is_object()) throw HarnessError(where + ": \"set\" must map parameter names to values");
            s.set = c["set"];
        }
        if (c.contains("every")) {
            const auto &v = c["every"];
            const std::string want = ": \"every\" must map entity kinds to {\"param\": value} objects";
            if (!v.is_object()) throw HarnessError(where + want);
            for (const auto &[_, values] : v.items())
                if (!values.is_object()) throw HarnessError(where + want);
            s.every = v;
        }
        if (c.contains("add")) {
            const auto &v = c["add"];
            if (!v.is_object()) throw HarnessError(where + ": \"add\" must map entity kinds to lists of entities");
            for (const auto &[kind, list] : v.items()) {
                if (!list.is_array()) throw HarnessError(where + ": add." + kind + " must be a list of entities");
                for (const auto &e : list) {
                    if (!e.is_object() || !e.contains("name") || !e["name"].is_string())
                        throw HarnessError(where + ": add." + kind + ": each entity needs a \"name\" string");
                    if (e.contains("count") && (!e["count"].is_number_unsigned() || e["count"].get<uint64_t>() == 0 ||
                                                e["count"].get<uint64_t>() > 100000))
                        throw HarnessError(where + ": add." + kind + ": \"count\" must be a whole number in 1..100000");
                }
            }
            s.add = v;
        }
        if (c.contains("alone")) {
            if (!c["alone"].is_boolean()) throw HarnessError(where + ": \"alone\" must be true or false");
            s.alone = c["alone"].get<bool>();
        }
        const std::string expect = c.value("expect", "accept");
        if (expect != "accept" && expect != "reject")
            throw HarnessError(where + ": \"expect\" is '" + expect + "'; use \"accept\" or \"reject\"");
        s.expect_reject = expect == "reject";
        s.message = c.value("message", "");
        if (s.expect_reject && s.message.empty())
            throw HarnessError(where + ": a rejected case needs a \"message\": a substring the refusal must contain");
        if (!s.expect_reject && !s.message.empty())
            throw HarnessError(where + ": \"message\" is only for \"expect\": \"reject\"");
        if (c.contains("size")) {
            const auto &v = c["size"];
            if (!v.is_array() || v.size() != 2 || !v[0].is_number_unsigned() || !v[1].is_number_unsigned() ||
                v[0].get<uint64_t>() == 0 || v[1].get<uint64_t>() == 0 || v[0].get<uint64_t>() > 16384 ||
                v[1].get<uint64_t>() > 16384)
                throw HarnessError(where + ": \"size\" must be [width, height] within 1..16384, got " + v.dump());
            s.size = {{v[0].get<uint32_t>(), v[1].get<uint32_t>()}};
        }
        if (c.contains("camera")) {
            const auto &v = c["camera"];
            if (!v.is_object()) throw HarnessError(where + ": \"camera\" must be an object");
            scene::Camera cam = scene_camera;
            for (const auto &[key, value] : v.items()) {
                const std::string w = where + ": camera." + key;
                // A case's pose replaces the scene's path: the case means that pose at every time.
                if (key == "position") cam.position = vec3_of(value, w), cam.path = {};
                else if (key == "target") cam.target = vec3_of(value, w), cam.path = {};
                else if (key == "up") cam.up = vec3_of(value, w);
                else if (key == "fov_y_degrees") cam.fov_y_degrees = number_of(value, w);
                else if (key == "near") cam.near_plane = number_of(value, w);
                else if (key == "far") cam.far_plane = number_of(value, w);
                else throw HarnessError(w + ": unknown; known: position, target, up, fov_y_degrees, near, far");
            }
            s.camera = cam;
        }
        s.bound = c.contains("bound") ? number_of(c["bound"], where + ": bound") : file_bound;
        out.push_back(std::move(s));
    }
    return out;
}

} // namespace atl::metrics
