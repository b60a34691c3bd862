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
    if (!v.is_array() || v.size() != 3) throw HarnessError(where + " must be an array of 3 numbers, got " + v.dump());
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

// A partial "camera" object laid over `base`; a position or target replaces a camera path, so
// the case means that pose at every time.
scene::Camera camera_of(const Json &v, const std::string &where, scene::Camera cam) {
    if (!v.is_object()) throw HarnessError(where + ": \"camera\" must be an object");
    for (const auto &[key, value] : v.items()) {
        const std::string w = where + ": camera." + key;
        if (key == "position") cam.position = vec3_of(value, w), cam.path = {};
        else if (key == "target") cam.target = vec3_of(value, w), cam.path = {};
        else if (key == "up") cam.up = vec3_of(value, w);
        else if (key == "fov_y_degrees") cam.fov_y_degrees = number_of(value, w);
        else if (key == "near") cam.near_plane = number_of(value, w);
        else if (key == "far") cam.far_plane = number_of(value, w);
        else throw HarnessError(w + ": unknown; known: position, target, up, fov_y_degrees, near, far");
    }
    return cam;
}

// Both ends of a motion must have one shape, so every frame between them is defined.
void same_shape(const Json &a, const Json &b, const std::string &where) {
    const bool numbers = a.is_number() && b.is_number();
    const bool arrays = a.is_array() && b.is_array() && a.size() == b.size();
    const bool objects = a.is_object() && b.is_object() && a.size() == b.size();
    if (!numbers && !arrays && !objects && a != b)
        throw HarnessError(where + ": \"from\" has " + a.dump() + " where \"to\" has " + b.dump() +
                           "; give both ends the same keys, numbers or arrays of one length (other values equal)");
    if (arrays)
        for (size_t k = 0; k < a.size(); ++k) same_shape(a[k], b[k], where + "[" + std::to_string(k) + "]");
    if (objects)
        for (const auto &[key, value] : a.items()) {
            if (!b.contains(key))
                throw HarnessError(where + ": \"" + key + "\" is in \"from\" but not in \"to\"; name it at both ends");
            same_shape(value, b[key], where + "." + key);
        }
}

StressMotion motion_of(const Json &v, const std::string &where, const scene::Camera &base) {
    const std::string w = where + ": motion";
    if (!v.is_object()) throw HarnessError(w + " must be an object with frames, max_jump, from and to");
    for (const auto &[key, _] : v.items())
        if (key != "frames" && key != "time_step" && key != "max_jump" && key != "from" && key != "to" &&
            !key.starts_with("_"))
            throw HarnessError(w + ": unknown key '" + key + "'; known: frames, time_step, max_jump, from, to");
    StressMotion m;
    if (!v.contains("frames") || !v["frames"].is_number_unsigned() || v["frames"].get<uint64_t>() < 2 ||
        v["frames"].get<uint64_t>() > 1000)
        throw HarnessError(w + ".frames must be a whole number in 2..1000");
    m.frames = v["frames"].get<uint32_t>();
    if (v.contains("time_step")) {
        number_of(v["time_step"], w + ".time_step");
        m.time_step = v["time_step"].get<double>();
    }
    if (!v.contains("max_jump"))
        throw HarnessError(w + ".max_jump is missing: state the largest mean change from one frame to the next");
    number_of(v["max_jump"], w + ".max_jump"); // a finite number, kept in double precision
    m.max_jump = v["max_jump"].get<double>();
    if (!v.contains("from") || !v.contains("to") || !v["from"].is_object() || !v["to"].is_object())
        throw HarnessError(w + " needs \"from\" and \"to\" objects (each with set, every and/or camera)");
    const Json &from = v["from"], &to = v["to"];
    for (const auto *end : {&from, &to})
        for (const auto &[key, _] : end->items())
            if (key != "set" && key != "every" && key != "camera")
                throw HarnessError(w + ": unknown key '" + key + "' in an end; known: set, every, camera");
    same_shape(from, to, w);
    m.from_set = from.value("set", Json::object());
    m.to_set = to.value("set", Json::object());
    m.from_every = from.value("every", Json::object());
    m.to_every = to.value("every", Json::object());
    if (from.contains("camera")) {
        m.from_camera = camera_of(from["camera"], w + ".from", base);
        m.to_camera = camera_of(to["camera"], w + ".to", base);
    }
    return m;
}

} // namespace

namespace {
Json lerp_value(const Json &a, const Json &b, double t, bool in_array) {
    if (a.is_number() && b.is_number()) {
        const double v = a.get<double>() + (b.get<double>() - a.get<double>()) * t;
        // A scalar written as a whole number at both ends is an integer or enum parameter's;
        // vectors are floats however they are written.
        if (!in_array && a.is_number_integer() && b.is_number_integer()) return static_cast<int64_t>(std::llround(v));
        return v;
    }
    if (a.is_array() && b.is_array() && a.size() == b.size()) {
        Json out = Json::array();
        for (size_t k = 0; k < a.size(); ++k) out.push_back(lerp_value(a[k], b[k], t, true));
        return out;
    }
    if (a.is_object() && b.is_object()) {
        Json out = Json::object();
        for (const auto &[key, value] : a.items())
            out[key] = b.contains(key) ? lerp_value(value, b[key], t, false) : value;
        return out;
    }
    return a;
}
} // namespace

Json lerp_json(const Json &a, const Json &b, double t) { return lerp_value(a, b, t, false); }

scene::Camera lerp_camera(const scene::Camera &a, const scene::Camera &b, double t) {
    scene::Camera c = a;
    auto mix = [t](float x, float y) { return static_cast<float>(x + (y - x) * t); };
    for (size_t k = 0; k < 3; ++k) {
        c.position[k] = mix(a.position[k], b.position[k]);
        c.target[k] = mix(a.target[k], b.target[k]);
        c.up[k] = mix(a.up[k], b.up[k]);
    }
    c.fov_y_degrees = mix(a.fov_y_degrees, b.fov_y_degrees);
    c.near_plane = mix(a.near_plane, b.near_plane);
    c.far_plane = mix(a.far_plane, b.far_plane);
    return c;
}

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

std::vector<StressCase> parse_stress_file(const std::string &text, const std::string &path, const std::string &plugin,
                                          const scene::Camera &scene_camera) {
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

    const std::set<std::string> case_keys = {"name",   "about", "set",   "expect", "message", "size",
                                             "camera", "bound", "every", "add",    "alone",   "motion"};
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
                                   "camera, bound, motion");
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
        if (c.contains("camera")) s.camera = camera_of(c["camera"], where, scene_camera);
        if (c.contains("motion")) {
            s.motion = motion_of(c["motion"], where, s.camera.value_or(scene_camera));
            if (s.expect_reject) throw HarnessError(where + ": a rejected case cannot be in motion; drop \"motion\"");
        }
        s.bound = c.contains("bound") ? number_of(c["bound"], where + ": bound") : file_bound;
        out.push_back(std::move(s));
    }
    return out;
}

} // namespace atl::metrics
