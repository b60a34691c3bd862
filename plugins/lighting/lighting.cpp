// Lighting: any number of directional, spot and point lights (entity kinds), uploaded as one
// std430 buffer ("lights.data") sized from the light count, and a shadow map for every
// directional or spot light that casts one, all layers of one depth array ("shadow.maps") sized
// from the scene: one layer per shadow-casting light at the requested size. One instanced pass
// renders each map from every plugin's depth-phase drawables and is cached per map; within it the
// still casters' depth is kept apart (static_cache), so an animated caster costs a copy of that
// depth and its own draw, not the whole map again. Geometry
// plugins read both as optional reads; the shading math lives in shaders/atoll/lighting.glsl.
#include "clusters.hpp"
#include "shadow_fit.hpp"

#include "atoll/gl.hpp"
#include "atoll/hash.hpp"
#include "atoll/lighting.hpp"
#include "atoll/settings.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace {

using atl::lighting::Header;
using atl::lighting::Light;

const char *const k_map_sizes[] = {"512", "1024", "2048", "4096", "8192", nullptr};
const uint32_t k_map_size_values[] = {512, 1024, 2048, 4096, 8192};
const char *const k_fit_modes[] = {"manual", "scene_bounds", nullptr};
enum Fit { k_fit_manual = 0, k_fit_scene_bounds = 1 };
const char *const k_cluster_modes[] = {"auto", "off", "on", nullptr};
enum Clustering { k_cluster_auto = 0, k_cluster_off = 1, k_cluster_on = 2 };
// clustering=auto clusters from this many ranged lights on: where clustered shading overtakes
// looping over every light (plugins/lighting/README.md, "Clustered shading").
constexpr size_t k_cluster_auto_threshold = 16;
// static_cache keeps a map's still casters apart when they draw at least one triangle per this
// many of its texels; fewer are drawn again with the animated ones, which beats copying the map.
constexpr uint64_t k_texels_per_cached_triangle = 256;
// All maps together may take this much memory: 128 lights at 1024^2, or 32 at 2048^2.
constexpr uint64_t k_shadow_budget_bytes = 512ull << 20;

glm::vec3 vec(const std::array<float, 3> &v) { return {v[0], v[1], v[2]}; }

class Lighting final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.lighting",
                "Lighting",
                2,
                0,
                0,
                "Any number of directional, spot and point lights in one buffer; shadow maps for directional and "
                "spot lights with PCF.",
                {},
                {"lights", "shadows"}};
    }

    explicit Lighting(atl::Host &host)
        : Plugin(host),
          settings_(host, settings_list()), kinds_{kind(host, k_directional), kind(host, k_spot), kind(host, k_point)} {
        atl::load_gl(host);
        host.add_resource(atl::ResourceSpec{"lights.data", ATOLL_FORMAT_BUFFER, 0.0f, Header::bytes_for(1), 0, 0, 0,
                                            [this](std::array<uint32_t, 3> &size) {
                                                size = {Header::bytes_for(lit_count()), 0, 0};
                                                return true;
                                            }});
        host.add_resource(atl::ResourceSpec{"shadow.maps", ATOLL_FORMAT_DEPTH32F, 1.0f, 512, 512,
                                            ATOLL_RESOURCE_PERSISTENT, 1,
                                            [this](std::array<uint32_t, 3> &size) { return shadow_size(size); }});

        host.add_resource(atl::ResourceSpec{"lights.clusters", ATOLL_FORMAT_BUFFER, 0.0f, 112, 0, 0, 0,
                                            [this](std::array<uint32_t, 3> &size) {
                                                sources();
                                                uint32_t dims[4];
                                                atl::lighting::cluster_dims(uint32_t(ranged_count_), dims);
                                                size = {uint32_t(atl::lighting::ClusterHeader::bytes_for(dims)), 0, 0};
                                                return true;
                                            }});

        atl::PassSpec upload{"lighting.upload", {}, {"lights.data"}, ATOLL_PASS_NO_FRAMEBUFFER};
        upload.depends_hash = [this](const atl::PassContext &ctx) { return upload_hash(ctx); };
        host.add_pass(upload, [this](const atl::PassContext &ctx) { this->upload(ctx); });

        atl::PassSpec cluster{"lighting.cluster", {}, {"lights.clusters"}, ATOLL_PASS_NO_FRAMEBUFFER};
        cluster.enabled = [this] { return clustered(); };
        cluster.depends_hash = [this](const atl::PassContext &ctx) {
            return atl::Hash(this->host().params_generation()).bytes(ctx.raw().camera, sizeof(atoll_camera)).value();
        };
        host.add_pass(cluster, [this](const atl::PassContext &ctx) { upload_clusters(ctx); });

        atl::PassSpec shadow{"lighting.shadow", {}, {"shadow.maps"}};
        shadow.depends_hash = [this](const atl::PassContext &ctx) { return shadow_hash(ctx); };
        shadow.instance_count = [this] { return uint32_t(caster_count()); };
        shadow.instance_name = [this](uint32_t k) { return caster(k).name; };
        host.add_pass(shadow, [this](const atl::PassContext &ctx) { render_shadow(ctx); });
    }

    ~Lighting() override {
        glDeleteQueries(1, &still_.query);
        glDeleteFramebuffers(1, &still_.framebuffer);
        glDeleteTextures(1, &still_.texture);
    }

private:
    enum Type { k_directional, k_spot, k_point };
    struct Settings {
        std::array<float, 3> ambient, center;
        double specular, shininess, bias, slope_bias, normal_offset, radius, near_plane, far_plane;
        int map_size; // index into k_map_size_values
        int64_t pcf;
        bool static_cache, snap;
        Fit fit;
        Clustering clustering;
    };
    // One light's parameters; a kind declares only those it has (a point light no direction).
    struct Declared {
        bool enabled, shadows;
        std::array<float, 3> position, direction, color;
        double intensity, c, l, q, range, inner, outer, near_plane, far_plane;
    };
    // One light as this frame sees it, whichever kind it came from.
    struct Source {
        Type type;
        std::string name;
        glm::vec3 position{0.0f}, direction{0.0f, -1.0f, 0.0f}, color{1.0f};
        float intensity = 1, c = 1, l = 0, q = 0, range = 0, inner = 0, outer = 0, near_plane = 0.5f, far_plane = 100;
        bool shadows = false;
    };
    struct ShadowSetup { // everything a shadow map's texels depend on, hashed bytewise
        glm::mat4 view, projection;
        float size, slope_bias, near_plane, far_plane;
    };

    static std::vector<atl::Setting<Settings>> settings_list() {
        static const double sweep[] = {0, 1, 2, 3, 4};
        static const double pcf_sweep[] = {0, 1, 2, 3};
        static const std::string clustering_about =
            "Lights with a range reach only the screen cells their sphere touches: auto (from " +
            std::to_string(k_cluster_auto_threshold) + " ranged lights), off, on.";
        return {
            atl::setting(&Settings::ambient, atl::vec3_param("ambient_color", ATOLL_PARAM_COLOR, {0.18f, 0.21f, 0.26f},
                                                             0, 64, "Ambient light.")),
            atl::setting(&Settings::specular, atl::float_param("specular_strength", 0.25, 0.0, 16.0,
                                                               "Specular colour scale of every surface.")),
            atl::setting(&Settings::shininess,
                         atl::float_param("shininess", 32.0, 0.0, 1e4, "Blinn-Phong specular power (0 = flat lobe).")),
            atl::setting(&Settings::map_size,
                         atl::quality_knob(atl::enum_param("shadow_map_size", k_map_sizes, 2,
                                                           "Shadow map texels per side, every map."),
                                           4, sweep)),
            atl::setting(&Settings::pcf,
                         atl::quality_knob(atl::int_param("pcf_radius", 1, 0, 3,
                                                          "PCF kernel (2r+1)^2 bilinear compare taps; 0 = one tap."),
                                           3, pcf_sweep)),
            atl::setting(&Settings::bias,
                         atl::float_param("constant_bias", 0.02, 0.0, 100.0, "Receiver depth bias, world units.")),
            atl::setting(&Settings::slope_bias, atl::float_param("slope_bias", 1.5, 0.0, 64.0,
                                                                 "glPolygonOffset factor while drawing casters.")),
            atl::setting(&Settings::normal_offset,
                         atl::float_param("normal_offset", 0.05, 0.0, 100.0,
                                          "Receiver offset along its normal at grazing light, world units.")),
            atl::setting(&Settings::center,
                         atl::vec3_param("shadow_center", ATOLL_PARAM_VEC3, {0.0f, 2.0f, 0.0f}, 0, 0,
                                         "Centre of the volume directional shadow maps cover.", ATOLL_PARAM_NO_RANGE)),
            atl::setting(&Settings::radius,
                         atl::float_param("shadow_radius", 36.0, 1e-3, 1e6, "Half-width of the covered volume.")),
            atl::setting(&Settings::near_plane,
                         atl::float_param("shadow_near", 0.0, 0.0, 1e9,
                                          "Near plane, distance from the light's eye (0 = auto).")),
            atl::setting(&Settings::far_plane,
                         atl::float_param("shadow_far", 0.0, 0.0, 1e9, "Far plane (0 = auto: 4 radii).")),
            atl::setting(&Settings::static_cache,
                         atl::bool_param("static_cache", true,
                                         "Keep each map's still casters' depth apart and, while a caster is animated, "
                                         "draw only the animated ones over a copy of it; off: every caster again.")),
            atl::setting(&Settings::fit, atl::enum_param("shadow_fit", k_fit_modes, k_fit_manual,
                                                         "Directional shadow volumes: manual "
                                                         "(shadow_center/radius/near/far) or fitted to the casters' "
                                                         "bounds.")),
            atl::setting(&Settings::snap,
                         atl::bool_param("shadow_snap", true,
                                         "shadow_fit=scene_bounds: snap the fitted volume to whole shadow-map texels "
                                         "(a square window of quantised size), so moving casters do not make still "
                                         "shadows shimmer.")),
            atl::setting(&Settings::clustering,
                         atl::enum_param("clustering", k_cluster_modes, k_cluster_auto, clustering_about.c_str())),
        };
    }

    static atl::Entities<Declared> kind(atl::Host &h, Type t) {
        std::vector<atl::Setting<Declared>> list = {
            atl::setting(&Declared::enabled, atl::bool_param("enabled", true, "Light on.")),
            atl::setting(&Declared::color,
                         atl::vec3_param("color", ATOLL_PARAM_COLOR, {1, 1, 1}, 0, 64, "Light colour.")),
            atl::setting(&Declared::intensity, atl::float_param("intensity", 1.0, 0.0, 64.0, "Intensity."))};
        auto add = [&](auto member, const atoll_param_desc &d) { list.push_back(atl::setting(member, d)); };
        if (t != k_directional) {
            add(&Declared::position, atl::vec3_param("position", ATOLL_PARAM_VEC3, {0, 10, 0}, 0, 0, "World position.",
                                                     ATOLL_PARAM_NO_RANGE));
            add(&Declared::c, atl::float_param("attenuation_constant", 0.5, 0.0, 1e6, "c in 1/(c + l d + q d^2)."));
            add(&Declared::l, atl::float_param("attenuation_linear", 0.125, 0.0, 1e6, "l in 1/(c + l d + q d^2)."));
            add(&Declared::q, atl::float_param("attenuation_quadratic", 0.0, 0.0, 1e6, "q in 1/(c + l d + q d^2)."));
            add(&Declared::range,
                atl::float_param("range", 0.0, 0.0, 1e6,
                                 "Distance where the light fades to exactly 0 (0 = unlimited, the reference scene's "
                                 "falloff); ranged lights can be clustered."));
        }
        if (t == k_directional) {
            // Shining from where the lit plugins' default sun is (atoll/lighting.hpp).
            const auto &sun = atl::lighting::k_default_sun_direction;
            add(&Declared::direction,
                atl::vec3_param("direction", ATOLL_PARAM_DIRECTION, {-sun[0], -sun[1], -sun[2]}, 0, 0,
                                "Direction the light travels (zero = straight down).", ATOLL_PARAM_NO_RANGE));
            add(&Declared::shadows, atl::bool_param("shadows", true, "Casts a shadow map."));
            return atl::Entities<Declared>(h, "directional_light", 64,
                                           "A light from infinitely far away: sun, moon, sky fill.", std::move(list));
        }
        if (t == k_point)
            return atl::Entities<Declared>(h, "point_light", 4096, "Light from a point in every direction.",
                                           std::move(list));
        add(&Declared::direction, atl::vec3_param("direction", ATOLL_PARAM_DIRECTION, {0.0f, -1.0f, 0.0f}, 0, 0,
                                                  "Axis of the cone (zero = straight down).", ATOLL_PARAM_NO_RANGE));
        add(&Declared::inner,
            atl::float_param("inner_angle", 15.0, 0.0, 180.0, "Half-angle of the full-intensity cone, degrees."));
        add(&Declared::outer,
            atl::float_param("outer_angle", 25.0, 0.0, 180.0, "Half-angle where the light reaches 0, degrees."));
        add(&Declared::shadows,
            atl::bool_param("shadows", false, "Casts a perspective shadow map (cones up to 85 degrees)."));
        add(&Declared::near_plane,
            atl::float_param("shadow_near", 0.5, 1e-4, 1e9, "Shadow map near plane, distance from the light."));
        add(&Declared::far_plane,
            atl::float_param("shadow_far", 100.0, 1e-3, 1e9, "Shadow map far plane: casters beyond it cast nothing."));
        return atl::Entities<Declared>(h, "spot_light", 1024, "A cone of light from a point.", std::move(list));
    }

    // This frame's lights, cached on the kinds' generations: shadow casters first, in the order
    // of their map layers, then the unlimited ones, then those with a range (the clustered ones).
    const std::vector<Source> &sources() const {
        uint64_t gen = 0; // each kind's only grows, so the sum moves when any does
        for (auto &k : kinds_) gen += k.generation();
        if (gen == sources_generation_ && sources_valid_) return sources_;
        std::vector<Source> shadowed, rest, ranged;
        for (int t = 0; t < 3; ++t) {
            for (const auto &e : kinds_[t].get()) {
                const Declared &d = e.value;
                if (!d.enabled) continue;
                Source s;
                s.type = Type(t);
                s.name = e.name;
                s.color = vec(d.color);
                s.intensity = float(d.intensity);
                if (t != k_point) s.direction = vec(d.direction);
                if (t != k_directional) {
                    s.position = vec(d.position);
                    s.c = float(d.c), s.l = float(d.l), s.q = float(d.q);
                    s.range = float(d.range);
                }
                if (t == k_spot) {
                    s.outer = float(d.outer);
                    s.inner = std::min(float(d.inner), s.outer);
                    s.near_plane = float(d.near_plane);
                    s.far_plane = float(d.far_plane);
                }
                s.shadows = t != k_point && d.shadows;
                (s.shadows ? shadowed : s.range > 0 ? ranged : rest).push_back(std::move(s));
            }
        }
        shadow_count_ = shadowed.size();
        ranged_count_ = ranged.size();
        sources_ = std::move(shadowed);
        sources_.insert(sources_.end(), rest.begin(), rest.end());
        sources_.insert(sources_.end(), ranged.begin(), ranged.end());
        sources_generation_ = gen;
        sources_valid_ = true;
        return sources_;
    }
    // The shadow-casting lights are the first caster_count() of sources(), light k on layer k.
    size_t caster_count() const {
        sources();
        return shadow_count_;
    }
    const Source &caster(size_t k) const {
        if (k >= caster_count())
            throw atl::Error("lighting: no shadow-casting light " + std::to_string(k) + " (there are " +
                             std::to_string(shadow_count_) + ")");
        return sources()[k];
    }
    uint32_t lit_count() const { return uint32_t(sources().size()); }
    // Whether the ranged lights (the last ranged_count_ of sources()) reach pixels through
    // "lights.clusters" instead of every pixel looping over them.
    bool clustered() const {
        sources();
        const Clustering mode = settings_.get().clustering;
        return ranged_count_ > 0 &&
               (mode == k_cluster_on || (mode == k_cluster_auto && ranged_count_ >= k_cluster_auto_threshold));
    }
    void upload_clusters(const atl::PassContext &ctx) const {
        const atoll_camera &cam = ctx.camera();
        const glm::mat4 view = glm::make_mat4(cam.view), projection = glm::make_mat4(cam.projection);
        const auto &list = sources();
        const auto head =
            atl::lighting::cluster_header(view, projection, cam.near_plane, cam.far_plane, uint32_t(ranged_count_));
        std::vector<atl::lighting::Sphere> spheres;
        spheres.reserve(ranged_count_);
        for (size_t k = list.size() - ranged_count_; k < list.size(); ++k)
            spheres.push_back({list[k].position, list[k].range});
        const auto mask = atl::lighting::assign_clusters(head, view, projection, spheres);
        const GLuint buffer = ctx.buffer("lights.clusters");
        if (!buffer)
            throw atl::Error("lighting.cluster: the host gave no buffer for 'lights.clusters'; update the host");
        glNamedBufferSubData(buffer, 0, sizeof head, &head);
        glNamedBufferSubData(buffer, sizeof head, GLsizeiptr(mask.size() * sizeof(uint32_t)), mask.data());
    }
    uint32_t map_size() const { return k_map_size_values[settings_.get().map_size]; }

    bool shadow_size(std::array<uint32_t, 3> &size) const {
        const uint32_t n = map_size();
        const uint64_t layers = std::max<uint64_t>(1, caster_count());
        const uint64_t bytes = layers * n * n * 4;
        if (bytes > k_shadow_budget_bytes)
            throw atl::Error("lighting: " + std::to_string(layers) + " shadow-casting lights at shadow_map_size " +
                             std::to_string(n) + " need " + std::to_string(bytes >> 20) +
                             " MiB of shadow maps, over the " + std::to_string(k_shadow_budget_bytes >> 20) +
                             " MiB limit; lower shadow_map_size or turn off some lights' shadows");
        size = {n, n, uint32_t(layers)};
        return true;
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

    // A directional light's orthographic view of the shadow volume. Manual: a box of
    // shadow_radius around shadow_center, seen along the light from two radii away.
    // scene_bounds: the tightest light-space box around the casters (shadow_fit.hpp); without
    // known bounds it falls back to manual, once saying so. A spot light's perspective view: its
    // cone (twice the outer angle, at most 170 degrees) from its position.
    ShadowSetup setup(const Source &light, const atoll_pass_context *ctx) const {
        const Settings &set = settings_.get();
        ShadowSetup s;
        std::memset(&s, 0, sizeof s); // padding-free, but hashed bytewise: keep it deterministic
        const glm::vec3 dir = atl::glsl::safe_normalize(light.direction, glm::vec3(0, -1, 0));
        const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
        if (light.type == k_spot) {
            if (!(light.far_plane > light.near_plane))
                throw atl::Error("lighting: spot light '" + light.name + "': shadow_far (" +
                                 std::to_string(light.far_plane) + ") must exceed shadow_near (" +
                                 std::to_string(light.near_plane) + ")");
            s.view = glm::lookAt(light.position, light.position + dir, up);
            const float fov = glm::radians(std::clamp(2.0f * light.outer, 1.0f, 170.0f));
            s.projection = glm::perspective(fov, 1.0f, light.near_plane, light.far_plane);
            s.near_plane = light.near_plane;
            s.far_plane = light.far_plane;
        } else {
            glm::vec3 mn, mx;
            const bool fit = set.fit == k_fit_scene_bounds;
            if (fit && caster_bounds(ctx, mn, mx)) {
                const auto v = atl::lighting::fit_directional(dir, mn, mx, set.snap ? map_size() : 0u);
                s.view = v.view;
                s.projection = v.projection;
                s.near_plane = v.near_plane;
                s.far_plane = v.far_plane;
            } else {
                if (fit && !warned_fit_) {
                    host().warn(
                        "lighting: shadow_fit=scene_bounds, but the casters' bounds are unknown (see above, or the "
                        "host is older); using the manual volume (shadow_center, shadow_radius)");
                    warned_fit_ = true;
                }
                const glm::vec3 center = vec(set.center);
                const float r = float(set.radius);
                s.view = glm::lookAt(center - dir * (2.0f * r), center, up);
                s.near_plane = set.near_plane > 0 ? float(set.near_plane) : 0.0f;
                s.far_plane = set.far_plane > 0 ? float(set.far_plane) : 4.0f * r;
                if (!(s.far_plane > s.near_plane))
                    throw atl::Error("lighting: shadow_far (" + std::to_string(s.far_plane) +
                                     ") must exceed shadow_near (" + std::to_string(s.near_plane) +
                                     "); set shadow_far larger or 0 for automatic");
                s.projection = glm::ortho(-r, r, -r, r, s.near_plane, s.far_plane);
            }
        }
        s.size = float(map_size());
        s.slope_bias = float(set.slope_bias);
        return s;
    }

    // The list depends on this plugin's parameters and entities and, with a fitted volume, on
    // the casters' bounds through the shadow matrices: a moving caster must re-upload them, or
    // the lit passes would look up the re-fitted map with the old matrix.
    uint64_t upload_hash(const atl::PassContext &ctx) const {
        const uint64_t g = host().params_generation();
        if (settings_.get().fit != k_fit_scene_bounds) return g;
        atl::Hash h(g);
        for (size_t k = 0; k < caster_count(); ++k) h.add(setup(caster(k), &ctx.raw()));
        return h.value();
    }

    uint64_t shadow_hash(const atl::PassContext &ctx) const {
        atl::Hash h;
        h.add(setup(caster(ctx.instance()), &ctx.raw()));
        const auto *svc = ctx.raw().services;
        if (svc->struct_size >= offsetof(atoll_pass_services, drawables_generation) + sizeof(void *) &&
            svc->drawables_generation)
            h.add(svc->drawables_generation(&ctx.raw(), ATOLL_PHASE_DEPTH));
        else h.add(uint64_t(ctx.frame())); // a host that cannot tell: re-render every frame
        return h.value();
    }

    // The host attached layer ctx.instance() of shadow.maps and set the viewport to the map.
    // With static_cache the still casters are drawn into the layer of the same index in
    // still_'s texture when what they show changed (the light's view, their plugins' parameters),
    // copied into the map, and the animated casters drawn over the copy: the depth test keeps
    // the nearer of both, as one draw of every caster would.
    void render_shadow(const atl::PassContext &ctx) {
        const uint32_t layer = ctx.instance();
        const ShadowSetup s = setup(caster(layer), &ctx.raw());
        if (!settings_.get().static_cache || !ctx.selects_drawables()) {
            draw_casters(ctx, s, ATOLL_DRAWABLES_ALL, true);
            return;
        }
        const GLuint map = ctx.texture("shadow.maps");
        GLint target = 0, size = 0, layers = 0;
        glGetTextureParameteriv(map, GL_TEXTURE_TARGET, &target);
        glGetTextureLevelParameteriv(map, 0, GL_TEXTURE_WIDTH, &size);
        glGetTextureLevelParameteriv(map, 0, GL_TEXTURE_DEPTH, &layers);
        // The still depth takes the maps' memory again: kept only while both fit the maps' limit.
        if (2 * uint64_t(size) * uint64_t(size) * uint64_t(layers) * 4 > k_shadow_budget_bytes) {
            still_.release();
            draw_casters(ctx, s, ATOLL_DRAWABLES_ALL, true);
            return;
        }
        still_.resize(uint32_t(size), uint32_t(layers));
        const uint64_t h =
            atl::Hash().add(s).add(ctx.drawables_generation(ATOLL_PHASE_DEPTH, ATOLL_DRAWABLES_STILL)).value();
        if (still_.hashes[layer] == h && !still_.worth_copying(layer)) {
            draw_casters(ctx, s, ATOLL_DRAWABLES_ALL, true);
            return;
        }
        if (still_.hashes[layer] != h) {
            glBindFramebuffer(GL_FRAMEBUFFER, still_.framebuffer);
            glNamedFramebufferTextureLayer(still_.framebuffer, GL_DEPTH_ATTACHMENT, still_.texture, 0, GLint(layer));
            // Counted unless a caller already counts primitives around the frame (queries of a
            // target do not nest); uncounted still depth is kept.
            GLint counting = 0;
            glGetQueryiv(GL_PRIMITIVES_GENERATED, GL_CURRENT_QUERY, &counting);
            still_.primitives[layer] = std::nullopt;
            if (!counting) glBeginQuery(GL_PRIMITIVES_GENERATED, still_.query);
            draw_casters(ctx, s, ATOLL_DRAWABLES_STILL, true);
            if (!counting) {
                glEndQuery(GL_PRIMITIVES_GENERATED);
                GLuint n = 0;
                glGetQueryObjectuiv(still_.query, GL_QUERY_RESULT, &n);
                still_.primitives[layer] = n;
            }
            glBindFramebuffer(GL_FRAMEBUFFER, ctx.framebuffer());
            still_.hashes[layer] = h;
        }
        glCopyImageSubData(still_.texture, GL_TEXTURE_2D_ARRAY, 0, 0, 0, GLint(layer), map, GLenum(target), 0, 0, 0,
                           target == GL_TEXTURE_2D_ARRAY ? GLint(layer) : 0, size, size, 1);
        draw_casters(ctx, s, ATOLL_DRAWABLES_ANIMATED, false);
    }

    void draw_casters(const atl::PassContext &ctx, const ShadowSetup &s, uint32_t selection, bool clear) const {
        glDepthMask(GL_TRUE);
        if (clear) {
            glClearDepth(1.0);
            glClear(GL_DEPTH_BUFFER_BIT);
        }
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
        if (selection == ATOLL_DRAWABLES_ALL) ctx.draw_drawables(ATOLL_PHASE_DEPTH, cam);
        else ctx.draw_drawables(ATOLL_PHASE_DEPTH, cam, selection);
        glDisable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(0.0f, 0.0f);
    }

    Light make(const Source &src, uint32_t layer, const atoll_pass_context *ctx) const {
        const Settings &set = settings_.get();
        const float types[] = {atl::glsl::ATOLL_LIGHT_DIRECTIONAL, atl::glsl::ATOLL_LIGHT_SPOT,
                               atl::glsl::ATOLL_LIGHT_POINT};
        Light l;
        std::memset(&l, 0, sizeof l);
        l.position_type = glm::vec4(src.position, types[src.type]);
        l.direction_range = glm::vec4(src.type == k_point ? glm::vec3(0) : src.direction, src.range);
        l.color_intensity = glm::vec4(src.color, src.intensity);
        l.attenuation = glm::vec4(src.c, src.l, src.q, float(set.specular));
        if (src.type == k_directional) l.attenuation = glm::vec4(0.0f, 0.0f, 0.0f, l.attenuation.w);
        l.cone_shadow = glm::vec4(-1.0f, -1.0f, -1.0f, float(set.shininess));
        if (src.type == k_spot) {
            l.cone_shadow.x = std::cos(glm::radians(src.inner));
            l.cone_shadow.y = std::cos(glm::radians(src.outer));
        }
        l.shadow_params = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
        l.shadow_matrix = glm::mat4(1.0f);
        if (src.shadows) {
            const ShadowSetup s = setup(src, ctx);
            glm::mat4 bias(1.0f); // NDC -> [0,1]^3
            bias = glm::translate(bias, glm::vec3(0.5f));
            bias = glm::scale(bias, glm::vec3(0.5f));
            l.shadow_matrix = bias * s.projection * s.view;
            l.cone_shadow.z = float(layer);
            // Orthographic depth is linear, so the bias in world units divides by the range.
            // Perspective depth is not; the same division over-biases far receivers a little
            // (slope bias and normal offset carry most of the work there).
            l.shadow_params = glm::vec4(float(set.bias) / (s.far_plane - s.near_plane), float(set.normal_offset),
                                        float(set.pcf), 1.0f);
        }
        return l;
    }

    void upload(const atl::PassContext &ctx) {
        const auto &list = sources();
        std::vector<Light> lights;
        lights.reserve(list.size());
        for (size_t k = 0; k < list.size(); ++k) lights.push_back(make(list[k], uint32_t(k), &ctx.raw()));
        Header head;
        std::memset(&head, 0, sizeof head);
        head.count = uint32_t(lights.size());
        head.shadow_count = uint32_t(shadow_count_);
        head.everywhere = uint32_t(lights.size() - (clustered() ? ranged_count_ : 0));
        head.layout_version = atl::lighting::k_layout_version;
        const glm::vec3 amb = vec(settings_.get().ambient);
        head.ambient[0] = amb.x, head.ambient[1] = amb.y, head.ambient[2] = amb.z;
        const GLuint buffer = ctx.buffer("lights.data");
        if (!buffer) throw atl::Error("lighting.upload: the host gave no buffer for 'lights.data'; update the host");
        glNamedBufferSubData(buffer, 0, sizeof head, &head);
        if (!lights.empty())
            glNamedBufferSubData(buffer, sizeof head, GLsizeiptr(lights.size() * sizeof(Light)), lights.data());
    }

    // The still casters' depth of every map (static_cache), shaped like shadow.maps' texture.
    struct StillDepth {
        GLuint texture = 0, framebuffer = 0, query = 0;
        uint32_t size = 0, layers = 0;
        std::vector<std::optional<uint64_t>> hashes;   // per layer: what it holds (setup, generation)
        std::vector<std::optional<GLuint>> primitives; // per layer: the still casters' triangles
        // A few still triangles are cheaper to draw again than the map is to copy (on llvmpipe a
        // 2048² copy costs about what drawing 10k to 20k depth-only triangles does).
        bool worth_copying(uint32_t layer) const {
            const auto &n = primitives[layer];
            return !n || uint64_t(*n) * k_texels_per_cached_triangle >= uint64_t(size) * size;
        }
        void release() {
            glDeleteTextures(1, &texture);
            texture = 0, size = 0, layers = 0;
        }
        void resize(uint32_t n, uint32_t count) {
            if (texture && n == size && count == layers) return;
            glDeleteTextures(1, &texture);
            glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &texture);
            glTextureStorage3D(texture, 1, GL_DEPTH_COMPONENT32F, GLsizei(n), GLsizei(n), GLsizei(count));
            if (!framebuffer) {
                glCreateFramebuffers(1, &framebuffer);
                glNamedFramebufferDrawBuffer(framebuffer, GL_NONE);
                glNamedFramebufferReadBuffer(framebuffer, GL_NONE);
                glCreateQueries(GL_PRIMITIVES_GENERATED, 1, &query);
            }
            size = n, layers = count;
            hashes.assign(count, std::nullopt);
            primitives.assign(count, std::nullopt);
        }
    };

    mutable atl::Settings<Settings> settings_;
    mutable atl::Entities<Declared> kinds_[3];
    StillDepth still_;
    mutable std::vector<Source> sources_;
    mutable size_t shadow_count_ = 0, ranged_count_ = 0;
    mutable uint64_t sources_generation_ = 0;
    mutable bool sources_valid_ = false;
    mutable bool warned_fit_ = false;
};

} // namespace

ATOLL_PLUGIN(Lighting)
