// Lighting: the seed's four lights (two shadow-casting directional, one spot, one point) plus up
// to 256 extra point lights, uploaded as one std430 buffer ("lights.data"), and a depth-32F
// shadow map per shadow-casting directional light ("shadow.dir0", "shadow.dir1") drawn from
// every plugin's depth-phase drawables. Geometry plugins read both as optional reads; the
// shading math lives in shaders/atoll/lighting.glsl.
#include "lights_layout.hpp"
#include "shadow_fit.hpp"

#include "atoll/plugin.hpp"

#include <glad/gl.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <string>
#include <vector>

namespace {

using atl::lighting::Header;
using atl::lighting::Light;

const char *const k_map_sizes[] = {"512", "1024", "2048", "4096", "8192", nullptr};
const uint32_t k_map_size_values[] = {512, 1024, 2048, 4096, 8192};
// The shadow textures are declared once, at init, before the scene's parameters arrive, so they
// are declared at the largest product size and the chosen size is a viewport into their corner
// (uv scaled in the lookup). 8192 (the error reference) needs ATOLL_LIGHTING_MAX_SHADOW=8192 at
// start: two 8192^2 depth maps are 512 MiB and cost llvmpipe 1.7 s to allocate.
uint32_t shadow_texture_size() {
    const char *e = std::getenv("ATOLL_LIGHTING_MAX_SHADOW");
    return e && std::string(e) == "8192" ? 8192u : 4096u;
}
const char *const k_shadow_names[] = {"shadow.dir0", "shadow.dir1"};
const char *const k_fit_modes[] = {"manual", "scene_bounds", nullptr};
enum Fit { k_fit_manual = 0, k_fit_scene_bounds = 1 };

uint64_t fnv(uint64_t h, const void *data, size_t n) {
    const auto *p = static_cast<const unsigned char *>(data);
    for (size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 1099511628211ull;
    return h;
}

class Lighting final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.lighting", "Lighting", 1, 0, 0,
                "Directional, point and spot lights in one buffer; directional shadow maps with PCF.",
                {}, {"lights", "shadows"}};
    }

    explicit Lighting(atl::Host &host) : Plugin(host) {
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(host.gl_loader())))
            throw atl::Error("lighting: cannot load OpenGL functions through the host");
        ambient_ = host.add_vec3("ambient_color", ATOLL_PARAM_COLOR, {0.18f, 0.21f, 0.26f}, 0, 64, "Ambient light.");
        specular_ = host.add_float("specular_strength", 0.25, 0.0, 16.0, "Specular colour scale of every surface.");
        shininess_ = host.add_float("shininess", 32.0, 0.0, 1e4, "Blinn-Phong specular power (0 = flat lobe).");
        const std::array<float, 3> dir_defaults[2] = {{-0.45f, -0.75f, -0.35f}, {0.6f, -0.5f, -0.3f}};
        const std::array<float, 3> dir_colors[2] = {{1.0f, 0.95f, 0.85f}, {0.35f, 0.4f, 0.55f}};
        for (int k = 0; k < 2; ++k) {
            auto &d = dir_[k];
            const std::string p = "dir" + std::to_string(k) + "_";
            d.enabled = host.add_bool(name(p + "enabled"), true, "Directional light on.");
            d.direction = host.add_vec3(name(p + "direction"), ATOLL_PARAM_DIRECTION, dir_defaults[k], 0, 0,
                                        "Direction the light travels (zero = straight down).", ATOLL_PARAM_NO_RANGE);
            d.color = host.add_vec3(name(p + "color"), ATOLL_PARAM_COLOR, dir_colors[k], 0, 64, "Light colour.");
            d.intensity = host.add_float(name(p + "intensity"), k == 0 ? 1.0 : 0.6, 0.0, 64.0, "Intensity.");
            d.shadows = host.add_bool(name(p + "shadows"), true, "Casts a shadow map.");
        }
        spot_.enabled = host.add_bool("spot0_enabled", true, "Spot light on.");
        spot_.position = host.add_vec3("spot0_position", ATOLL_PARAM_VEC3, {-6.0f, 10.0f, 6.0f}, 0, 0,
                                       "World position.", ATOLL_PARAM_NO_RANGE);
        spot_.direction = host.add_vec3("spot0_direction", ATOLL_PARAM_DIRECTION, {0.5f, -1.0f, -0.5f}, 0, 0,
                                        "Axis of the cone (zero = straight down).", ATOLL_PARAM_NO_RANGE);
        spot_.color = host.add_vec3("spot0_color", ATOLL_PARAM_COLOR, {1.0f, 0.6f, 0.3f}, 0, 64, "Light colour.");
        spot_.intensity = host.add_float("spot0_intensity", 3.0, 0.0, 64.0, "Intensity.");
        spot_inner_ = host.add_float("spot0_inner_angle", 15.0, 0.0, 180.0, "Half-angle of the full-intensity cone, degrees.");
        spot_outer_ = host.add_float("spot0_outer_angle", 25.0, 0.0, 180.0, "Half-angle where the light reaches 0, degrees.");
        add_attenuation(spot_, "spot0_");
        point_.enabled = host.add_bool("point0_enabled", true, "Point light on.");
        point_.position = host.add_vec3("point0_position", ATOLL_PARAM_VEC3, {5.0f, 4.0f, 4.0f}, 0, 0,
                                        "World position.", ATOLL_PARAM_NO_RANGE);
        point_.color = host.add_vec3("point0_color", ATOLL_PARAM_COLOR, {0.3f, 0.6f, 1.0f}, 0, 64, "Light colour.");
        point_.intensity = host.add_float("point0_intensity", 2.0, 0.0, 64.0, "Intensity.");
        add_attenuation(point_, "point0_");
        extra_ = host.add_int("extra_point_lights", 0, 0, 256, "Extra point lights on a ring (stress test).");
        extra_intensity_ = host.add_float("extra_intensity", 0.05, 0.0, 64.0, "Intensity of each extra light.");
        {
            static const double sweep[] = {0, 1, 2, 3, 4};
            auto d = atl::desc<atoll_param_desc>();
            d.name = "shadow_map_size";
            d.type = ATOLL_PARAM_ENUM;
            d.enum_names = k_map_sizes;
            d.default_value.i = 2;
            d.flags = ATOLL_PARAM_QUALITY_KNOB;
            d.reference_value.i = 4;
            d.sweep_values = sweep;
            d.sweep_count = 5;
            d.description = "Shadow map texels per side.";
            map_size_ = host.add_parameter(d);
            static const double pcf_sweep[] = {0, 1, 2, 3};
            d = atl::desc<atoll_param_desc>();
            d.name = "pcf_radius";
            d.type = ATOLL_PARAM_INT;
            d.default_value.i = 1;
            d.min = 0;
            d.max = 3;
            d.flags = ATOLL_PARAM_QUALITY_KNOB;
            d.reference_value.i = 3;
            d.sweep_values = pcf_sweep;
            d.sweep_count = 4;
            d.description = "PCF kernel (2r+1)^2 bilinear compare taps; 0 = one tap.";
            pcf_ = host.add_parameter(d);
        }
        bias_ = host.add_float("constant_bias", 0.02, 0.0, 100.0, "Receiver depth bias, world units.");
        slope_bias_ = host.add_float("slope_bias", 1.5, 0.0, 64.0, "glPolygonOffset factor while drawing casters.");
        normal_offset_ = host.add_float("normal_offset", 0.05, 0.0, 100.0, "Receiver offset along its normal at grazing light, world units.");
        center_ = host.add_vec3("shadow_center", ATOLL_PARAM_VEC3, {0.0f, 2.0f, 0.0f}, 0, 0,
                                "Centre of the volume the shadow maps cover.", ATOLL_PARAM_NO_RANGE);
        radius_ = host.add_float("shadow_radius", 36.0, 1e-3, 1e6, "Half-width of the covered volume.");
        near_ = host.add_float("shadow_near", 0.0, 0.0, 1e9, "Near plane, distance from the light's eye (0 = auto).");
        far_ = host.add_float("shadow_far", 0.0, 0.0, 1e9, "Far plane (0 = auto: 4 radii).");
        {
            auto d = atl::desc<atoll_param_desc>();
            d.name = "shadow_fit";
            d.type = ATOLL_PARAM_ENUM;
            d.enum_names = k_fit_modes;
            d.default_value.i = k_fit_manual;
            d.description = "Shadow volume: manual (shadow_center/radius/near/far) or fitted to the casters' bounds.";
            fit_ = host.add_parameter(d);
        }

        host.add_resource("lights.data", ATOLL_FORMAT_BUFFER, 0.0f, atl::lighting::k_buffer_bytes);
        for (const char *n : k_shadow_names)
            host.add_resource(n, ATOLL_FORMAT_DEPTH32F, 1.0f, texture_size_, texture_size_,
                              ATOLL_RESOURCE_PERSISTENT);
        registry_ = static_cast<const atoll_registry_suite_v1 *>(atl::detail::Entry<Lighting>::get_suite(
            ATOLL_SUITE_REGISTRY, ATOLL_SUITE_REGISTRY_VERSION));
        add_pass("lighting.upload", "lights.data", ATOLL_PASS_NO_FRAMEBUFFER, &Lighting::upload, &Lighting::upload_hash,
                 nullptr);
        add_pass("lighting.shadow.dir0", k_shadow_names[0], 0, &Lighting::shadow<0>, &Lighting::shadow_hash<0>,
                 [](Lighting &l) { return l.casts(0); });
        add_pass("lighting.shadow.dir1", k_shadow_names[1], 0, &Lighting::shadow<1>, &Lighting::shadow_hash<1>,
                 [](Lighting &l) { return l.casts(1); });
    }

private:
    struct Slot {
        atl::Param enabled, position, direction, color, intensity, shadows, c, l, q;
    };
    struct ShadowSetup { // everything a shadow map's texels depend on, hashed bytewise
        glm::mat4 view, projection;
        float size, slope_bias, near_plane, far_plane;
    };
    struct PassEntry {
        Lighting *self;
        std::string name;
        void (Lighting::*run)(const atoll_pass_context *);
        uint64_t (*hash)(Lighting &, const atoll_pass_context *);
        bool (*enabled)(Lighting &);
    };

    const char *name(const std::string &s) { return names_.emplace_back(s).c_str(); }
    void add_attenuation(Slot &s, const std::string &p) {
        s.c = host().add_float(name(p + "attenuation_constant"), 0.5, 0.0, 1e6, "c in 1/(c + l d + q d^2).");
        s.l = host().add_float(name(p + "attenuation_linear"), 0.125, 0.0, 1e6, "l in 1/(c + l d + q d^2).");
        s.q = host().add_float(name(p + "attenuation_quadratic"), 0.0, 0.0, 1e6, "q in 1/(c + l d + q d^2).");
    }

    // atl::PassSpec has no depends_hash or enabled callback, so these passes go to the C
    // registry directly; every callback catches, as the wrapper's trampolines do.
    void add_pass(const char *pass_name, const char *writes, uint32_t flags,
                  void (Lighting::*run)(const atoll_pass_context *),
                  uint64_t (*hash)(Lighting &, const atoll_pass_context *), bool (*enabled)(Lighting &)) {
        entries_.push_back(std::make_unique<PassEntry>(PassEntry{this, pass_name, run, hash, enabled}));
        const char *const write_list[] = {writes, nullptr};
        auto d = atl::desc<atoll_pass_desc>();
        d.name = pass_name;
        d.writes = write_list;
        d.flags = flags;
        d.user = entries_.back().get();
        d.execute = [](void *user, const atoll_pass_context *ctx) -> atoll_status {
            auto *e = static_cast<PassEntry *>(user);
            return atl::detail::guarded([e](const std::string &m) { e->self->host().error(m); }, e->name.c_str(),
                                        [&] { (e->self->*e->run)(ctx); });
        };
        d.depends_hash = [](void *user, const atoll_pass_context *ctx) -> uint64_t {
            auto *e = static_cast<PassEntry *>(user);
            try {
                return e->hash(*e->self, ctx);
            } catch (...) {
                return 0; // unknown inputs: a value that differs from a successful run's re-renders
            }
        };
        if (enabled)
            d.enabled = [](void *user) -> uint32_t {
                auto *e = static_cast<PassEntry *>(user);
                try {
                    return e->enabled(*e->self) ? 1u : 0u;
                } catch (...) {
                    return 0u;
                }
            };
        if (!registry_ || registry_->add_pass(host().raw(), &d) != ATOLL_OK)
            throw atl::Error(std::string("lighting: the host refused pass '") + pass_name + "' (message above)");
    }

    glm::vec3 vec(atl::Param p) const {
        const auto v = host().get_vec3(p);
        return {v[0], v[1], v[2]};
    }
    bool casts(int k) const { return host().get_bool(dir_[k].enabled) && host().get_bool(dir_[k].shadows); }
    uint32_t map_size() const {
        const uint32_t n = k_map_size_values[host().get_int(map_size_)];
        if (n > texture_size_)
            throw atl::Error("lighting: shadow_map_size " + std::to_string(n) + " exceeds the shadow textures (" +
                             std::to_string(texture_size_) + "); start with ATOLL_LIGHTING_MAX_SHADOW=8192 for the reference size");
        return n;
    }

    // The union of the depth-phase drawables' boxes now, false when the host cannot tell (an
    // older host, or a caster without bounds: the host's warning names it).
    bool caster_bounds(const atoll_pass_context *ctx, glm::vec3 &mn, glm::vec3 &mx) const {
        const auto *svc = ctx->services;
        if (svc->struct_size < offsetof(atoll_pass_services, drawables_bounds) + sizeof(void *) ||
            !svc->drawables_bounds)
            return false;
        float a[3], b[3];
        if (!svc->drawables_bounds(ctx, ATOLL_PHASE_DEPTH, a, b)) return false;
        mn = glm::vec3(a[0], a[1], a[2]), mx = glm::vec3(b[0], b[1], b[2]);
        return true;
    }

    // The light's orthographic view of the shadow volume. Manual: a box of shadow_radius around
    // shadow_center, seen along the light's direction from two radii away. scene_bounds: the
    // tightest light-space box around the casters (shadow_fit.hpp), so the map's texels cover
    // only where something can cast; without known bounds it falls back to manual, once saying so.
    ShadowSetup setup(int k, const atoll_pass_context *ctx) const {
        auto &h = host();
        const glm::vec3 dir = atl::glsl::safe_normalize(vec(dir_[k].direction), glm::vec3(0, -1, 0));
        ShadowSetup s;
        std::memset(&s, 0, sizeof s); // padding-free, but hashed bytewise: keep it deterministic
        glm::vec3 mn, mx;
        const bool fit = h.get_int(fit_) == k_fit_scene_bounds;
        if (fit && caster_bounds(ctx, mn, mx)) {
            const auto v = atl::lighting::fit_directional(dir, mn, mx);
            s.view = v.view;
            s.projection = v.projection;
            s.near_plane = v.near_plane;
            s.far_plane = v.far_plane;
        } else {
            if (fit && !warned_fit_) {
                h.warn("lighting: shadow_fit=scene_bounds, but the casters' bounds are unknown (see above, or the "
                       "host is older); using the manual volume (shadow_center, shadow_radius)");
                warned_fit_ = true;
            }
            const glm::vec3 center = vec(center_);
            const float r = float(h.get_float(radius_));
            const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
            s.view = glm::lookAt(center - dir * (2.0f * r), center, up);
            s.near_plane = h.get_float(near_) > 0 ? float(h.get_float(near_)) : 0.0f;
            s.far_plane = h.get_float(far_) > 0 ? float(h.get_float(far_)) : 4.0f * r;
            if (!(s.far_plane > s.near_plane))
                throw atl::Error("lighting: shadow_far (" + std::to_string(s.far_plane) + ") must exceed shadow_near (" +
                                 std::to_string(s.near_plane) + "); set shadow_far larger or 0 for automatic");
            s.projection = glm::ortho(-r, r, -r, r, s.near_plane, s.far_plane);
        }
        s.size = float(map_size());
        s.slope_bias = float(h.get_float(slope_bias_));
        return s;
    }

    // The list depends on this plugin's parameters and, with a fitted volume, on the casters'
    // bounds through the shadow matrices: a moving caster must re-upload them, or the lit passes
    // would look up the re-fitted map with the old matrix.
    static uint64_t upload_hash(Lighting &l, const atoll_pass_context *ctx) {
        uint64_t h = l.host().params_generation();
        if (l.host().get_int(l.fit_) != k_fit_scene_bounds) return h;
        for (int k = 0; k < 2; ++k)
            if (l.casts(k)) {
                const ShadowSetup s = l.setup(k, ctx);
                h = fnv(h, &s, sizeof s);
            }
        return h;
    }

    template <int K> static uint64_t shadow_hash(Lighting &l, const atoll_pass_context *ctx) {
        const ShadowSetup s = l.setup(K, ctx);
        uint64_t h = fnv(1469598103934665603ull, &s, sizeof s);
        const auto *svc = ctx->services;
        if (svc->struct_size >= offsetof(atoll_pass_services, drawables_generation) + sizeof(void *) &&
            svc->drawables_generation) {
            const uint64_t g = svc->drawables_generation(ctx, ATOLL_PHASE_DEPTH);
            h = fnv(h, &g, sizeof g);
        } else {
            h = fnv(h, &ctx->frame, sizeof ctx->frame); // a host that cannot tell: re-render every frame
        }
        return h;
    }

    template <int K> void shadow(const atoll_pass_context *ctx) {
        const ShadowSetup s = setup(K, ctx);
        const GLsizei n = GLsizei(s.size);
        glViewport(0, 0, n, n);
        glEnable(GL_SCISSOR_TEST); // clear only the used corner: the rest is never sampled
        glScissor(0, 0, n, n);
        glDepthMask(GL_TRUE);
        glClearDepth(1.0);
        glClear(GL_DEPTH_BUFFER_BIT);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(s.slope_bias, 1.0f);
        atoll_camera cam;
        std::memset(&cam, 0, sizeof cam);
        std::memcpy(cam.view, glm::value_ptr(s.view), sizeof cam.view);
        std::memcpy(cam.projection, glm::value_ptr(s.projection), sizeof cam.projection);
        const glm::vec3 eye = glm::vec3(glm::inverse(s.view)[3]);
        cam.position[0] = eye.x, cam.position[1] = eye.y, cam.position[2] = eye.z;
        cam.near_plane = s.near_plane;
        cam.far_plane = s.far_plane;
        ctx->services->draw_drawables(ctx, ATOLL_PHASE_DEPTH, &cam);
        glDisable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(0.0f, 0.0f);
        glDisable(GL_SCISSOR_TEST);
    }

    Light make(float type, glm::vec3 pos, glm::vec3 dir, glm::vec3 color, float intensity) const {
        Light l;
        std::memset(&l, 0, sizeof l);
        l.position_type = glm::vec4(pos, type);
        l.direction_range = glm::vec4(dir, 0.0f);
        l.color_intensity = glm::vec4(color, intensity);
        l.attenuation = glm::vec4(0.0f, 0.0f, 0.0f, float(host().get_float(specular_)));
        l.cone_shadow = glm::vec4(-1.0f, -1.0f, -1.0f, float(host().get_float(shininess_)));
        l.shadow_params = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
        l.shadow_matrix = glm::mat4(1.0f);
        return l;
    }
    void set_attenuation(Light &l, const Slot &s) const {
        auto &h = host();
        l.attenuation = glm::vec4(float(h.get_float(s.c)), float(h.get_float(s.l)), float(h.get_float(s.q)),
                                  l.attenuation.w);
    }

    void upload(const atoll_pass_context *ctx) {
        auto &h = host();
        std::vector<Light> lights;
        uint32_t shadow_count = 0;
        uint32_t map_light[2] = {0, 0};
        for (int k = 0; k < 2; ++k) {
            const auto &d = dir_[k];
            if (!h.get_bool(d.enabled)) continue;
            Light l = make(atl::glsl::ATOLL_LIGHT_DIRECTIONAL, glm::vec3(0), vec(d.direction), vec(d.color),
                           float(h.get_float(d.intensity)));
            if (casts(k)) {
                const ShadowSetup s = setup(k, ctx);
                const float scale = s.size / float(texture_size_);
                // NDC -> [0,1]^3, then uv into the used corner of the texture.
                glm::mat4 bias(1.0f);
                bias = glm::translate(bias, glm::vec3(0.5f * scale, 0.5f * scale, 0.5f));
                bias = glm::scale(bias, glm::vec3(0.5f * scale, 0.5f * scale, 0.5f));
                l.shadow_matrix = bias * s.projection * s.view;
                const float depth_range = s.far_plane - s.near_plane;
                l.cone_shadow.z = float(k);
                l.shadow_params = glm::vec4(float(h.get_float(bias_)) / depth_range,
                                            float(h.get_float(normal_offset_)), float(h.get_int(pcf_)), scale);
                ++shadow_count;
                map_light[k] = uint32_t(lights.size()) + 1;
            }
            lights.push_back(l);
        }
        if (h.get_bool(spot_.enabled)) {
            Light l = make(atl::glsl::ATOLL_LIGHT_SPOT, vec(spot_.position), vec(spot_.direction), vec(spot_.color),
                           float(h.get_float(spot_.intensity)));
            const float outer = float(h.get_float(spot_outer_)), inner = std::min(float(h.get_float(spot_inner_)), outer);
            l.cone_shadow.x = std::cos(glm::radians(inner));
            l.cone_shadow.y = std::cos(glm::radians(outer));
            set_attenuation(l, spot_);
            lights.push_back(l);
        }
        if (h.get_bool(point_.enabled)) {
            Light l = make(atl::glsl::ATOLL_LIGHT_POINT, vec(point_.position), glm::vec3(0), vec(point_.color),
                           float(h.get_float(point_.intensity)));
            set_attenuation(l, point_);
            lights.push_back(l);
        }
        // Extra lights on a golden-angle spiral over the shadow volume, hues around the wheel.
        const int extra = int(h.get_int(extra_));
        const glm::vec3 center = vec(center_);
        const float r = float(h.get_float(radius_));
        for (int i = 0; i < extra; ++i) {
            const float t = (float(i) + 0.5f) / float(extra), a = 2.39996323f * float(i);
            const glm::vec3 pos = center + glm::vec3(std::cos(a) * r * std::sqrt(t), 3.0f, std::sin(a) * r * std::sqrt(t));
            const glm::vec3 color = 0.5f + 0.5f * glm::cos(glm::vec3(0.0f, 2.094f, 4.189f) + a);
            Light l = make(atl::glsl::ATOLL_LIGHT_POINT, pos, glm::vec3(0), color, float(h.get_float(extra_intensity_)));
            set_attenuation(l, point_);
            lights.push_back(l);
        }
        Header head;
        std::memset(&head, 0, sizeof head);
        head.count = uint32_t(lights.size());
        head.shadow_count = shadow_count;
        head.map_light[0] = map_light[0], head.map_light[1] = map_light[1];
        const glm::vec3 amb = vec(ambient_);
        head.ambient[0] = amb.x, head.ambient[1] = amb.y, head.ambient[2] = amb.z;
        const GLuint buffer = ctx->services->buffer(ctx, "lights.data");
        if (!buffer) throw atl::Error("lighting.upload: the host gave no buffer for 'lights.data'; update the host");
        glNamedBufferSubData(buffer, 0, sizeof head, &head);
        if (!lights.empty())
            glNamedBufferSubData(buffer, sizeof head, GLsizeiptr(lights.size() * sizeof(Light)), lights.data());
    }

    const uint32_t texture_size_ = shadow_texture_size();
    const atoll_registry_suite_v1 *registry_ = nullptr;
    std::vector<std::unique_ptr<PassEntry>> entries_;
    std::deque<std::string> names_; // parameter names built at run time; the host copies them anyway
    Slot dir_[2], spot_, point_;
    atl::Param ambient_, specular_, shininess_, spot_inner_, spot_outer_, extra_, extra_intensity_, map_size_, pcf_,
        bias_, slope_bias_, normal_offset_, center_, radius_, near_, far_, fit_;
    mutable bool warned_fit_ = false;
};

} // namespace

ATOLL_PLUGIN(Lighting)
