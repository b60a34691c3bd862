// Tessellation: owns the tessellation policy (metric, partition mode, levels) and publishes it
// to every surface plugin as the buffer "tessellation.policy" (the contract of
// atoll/tessellation.hpp); draws the reference scene's tessellated quad, a grid of patches, as its own
// lit and shadow-casting surface, with a wireframe view.
#include "atoll/lighting.hpp"
#include "atoll/plugin.hpp"
#include "atoll/settings.hpp"
#include "atoll/gl.hpp"
#include "atoll/tessellation.hpp"

#include <glad/gl.h>

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace {

namespace tess = atl::tessellation;

const char *const k_metrics[] = {"uniform", "distance", "screen", "deviation", nullptr};
const char *const k_partitions[] = {"integer", "fractional_even", "fractional_odd", nullptr};

class Tessellation final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {
            "org.atoll.tessellation",
            "Tessellation",
            1,
            0,
            0,
            "Distance and screen-space adaptive tessellation policy for any surface plugin, and the reference scene's "
            "tessellated quad.",
            {},
            {"tessellation"}};
    }

    explicit Tessellation(atl::Host &host) : Plugin(host), config_(host, settings()) {
        atl::load_gl(host);
        GLint gl_max = 0;
        glGetIntegerv(GL_MAX_TESS_GEN_LEVEL, &gl_max);
        if (gl_max < 1)
            throw atl::Error("tessellation: this GL reports GL_MAX_TESS_GEN_LEVEL " + std::to_string(gl_max) +
                             "; it needs OpenGL 4.0 tessellation shaders");
        gl_max_ = float(gl_max);

        host.add_resource(atl::ResourceSpec{tess::k_resource, ATOLL_FORMAT_BUFFER, 0.0f, tess::k_bytes, 0, 0, 0, {}});
        atl::PassSpec policy{"tessellation.policy", {}, {tess::k_resource}, ATOLL_PASS_NO_FRAMEBUFFER};
        host.add_pass(policy, [this](const atl::PassContext &ctx) { publish(ctx); });

        atl::PassSpec spec{"tessellation.draw",
                           {"scene.color", "scene.depth", tess::k_resource},
                           {"scene.color", "scene.depth"},
                           ATOLL_PASS_GEOMETRY};
        spec.order = 10; // with the other surfaces after the terrain; the depth test sorts them out
        spec.optional_reads = atl::lighting::k_optional_reads;
        spec.enabled = [this] { return drawn(); };
        host.add_pass(spec, [this](const atl::PassContext &ctx) {
            const auto f = atl::lighting::features(ctx);
            const uint32_t partition = policy_.header.z;
            const GLuint program = variants_[partition].get(
                f, [&](const std::string &defines) { return build("shaders/surface.frag", defines); });
            bindings_.bind(ctx, f);
            draw(ctx.camera(), program, true);
            glDisable(GL_DEPTH_TEST); // draw() enables it, as drawables are depth-tested
            bindings_.unbind();
        });
        // Factors follow the main camera, so the caster changes whenever the view does: the
        // shadow maps re-render while the camera moves, and are kept while it stands still.
        host.add_drawable(
            "tessellation.quad", ATOLL_PHASE_DEPTH,
            [this](const atoll_draw_context &dc) {
                if (!published_ || !drawn()) return;
                GLuint &program = depth_programs_[policy_.header.z];
                if (!program) program = build("shaders/depth.frag", "");
                draw(*dc.camera, program, false);
            },
            {}, {}, ATOLL_DRAWABLE_FOLLOWS_VIEW,
            [this](const atoll_draw_context &, std::array<float, 3> &mn, std::array<float, 3> &mx) {
                return quad_bounds(mn, mx);
            });
    }

    ~Tessellation() override {
        glDeleteVertexArrays(1, &vao_);
        for (GLuint p : depth_programs_) glDeleteProgram(p);
    }

private:
    struct Config {
        int metric, partition;
        double near, far, min_level, max_level, target_pixels;
        bool quad;
        std::array<float, 3> center;
        double size;
        int patches;
        double bump_height, bump_waves;
        std::array<float, 3> color;
        bool wireframe;
        std::array<float, 3> wire_color;
        bool cull;
    };
    static std::vector<atl::Setting<Config>> settings() {
        static const double max_levels[] = {1, 2, 4, 8, 16, 32};
        return {
            atl::setting(&Config::metric,
                         atl::enum_param("metric", k_metrics, tess::k_distance,
                                         "uniform: every factor max_level; distance: the reference scene's ramp "
                                         "from max_level at near to min_level at far; screen: projected "
                                         "edge length over target_pixels; deviation: chords at most "
                                         "target_pixels from the surface, from its curvature.")),
            atl::setting(&Config::partition, atl::enum_param("partition", k_partitions, tess::k_fractional_odd,
                                                             "Spacing of the generated vertices (GLSL equal_spacing, "
                                                             "fractional_even_spacing, fractional_odd_spacing).")),
            atl::setting(&Config::near, atl::float_param("near", 10.0, 0.0, 1e9,
                                                         "Distance metric: at this distance and closer, max_level.")),
            atl::setting(&Config::far, atl::float_param("far", 80.0, 0.0, 1e9,
                                                        "Distance metric: at this distance and beyond, min_level; "
                                                        "far <= near steps from max to min at near (no ramp).")),
            atl::setting(&Config::min_level,
                         atl::float_param("min_level", 1.0, 1.0, 64.0, "Smallest factor any metric gives.")),
            atl::setting(&Config::max_level,
                         atl::quality_knob(atl::float_param("max_level", 64.0, 1.0, 64.0,
                                                            "Largest factor (also the uniform metric's), at most "
                                                            "the GL's GL_MAX_TESS_GEN_LEVEL."),
                                           64.0, max_levels)),
            atl::setting(&Config::target_pixels,
                         atl::float_param("target_pixels", 8.0, 1e-3, 1e6,
                                          "Screen metric: projected length of one generated segment, pixels; "
                                          "deviation metric: largest distance of a generated triangle from the "
                                          "surface, pixels.")),
            atl::setting(&Config::quad, atl::bool_param("quad", true,
                                                        "Draw the plugin's own tessellated quad (off: the policy "
                                                        "only, for other surfaces).")),
            atl::setting(&Config::center, atl::vec3_param("quad_center", ATOLL_PARAM_VEC3, {0, 0, 0}, 0, 0,
                                                          "Centre of the quad, world units.", ATOLL_PARAM_NO_RANGE)),
            atl::setting(&Config::size, atl::float_param("quad_size", 40.0, 0.0, 1e6, "Edge length of the quad.")),
            atl::setting(&Config::patches, atl::int_param("quad_patches", 8, 1, 256, "Patches per side of the quad.")),
            atl::setting(&Config::bump_height, atl::float_param("bump_height", 1.5, 0.0, 1e6,
                                                                "Height of the bumps displacing the quad (0: the "
                                                                "reference scene's flat quad).")),
            atl::setting(&Config::bump_waves,
                         atl::float_param("bump_waves", 3.0, 0.0, 1e3, "Bumps across the quad, per side.")),
            atl::setting(&Config::color, atl::vec3_param("quad_color", ATOLL_PARAM_COLOR, {0.75f, 0.55f, 0.35f}, 0, 64,
                                                         "Albedo of the quad.")),
            atl::setting(&Config::wireframe,
                         atl::bool_param("wireframe", false, "Draw the quad's triangles as lines.")),
            atl::setting(&Config::wire_color, atl::vec3_param("wire_color", ATOLL_PARAM_COLOR, {1.0f, 1.0f, 0.9f}, 0,
                                                              64, "Wireframe colour.")),
            atl::setting(&Config::cull, atl::bool_param("cull", true,
                                                        "Cull patches outside the drawing camera's view in the "
                                                        "control stage.")),
        };
    }

    bool drawn() const { return config_.get().quad; }

    bool quad_bounds(std::array<float, 3> &mn, std::array<float, 3> &mx) const {
        const Config &cfg = config_.get();
        const auto c = cfg.center;
        const float r = 0.5f * float(cfg.size), b = float(cfg.bump_height);
        mn = {c[0] - r, c[1] - b, c[2] - r}, mx = {c[0] + r, c[1] + b, c[2] + r};
        return drawn();
    }

    // The policy of this frame, for the main camera of this pass (the view every phase's
    // factors follow). The GL limit caps max_level here, and atoll_tess_limit caps every
    // computed factor again, so no metric ever asks the primitive generator for more.
    void publish(const atl::PassContext &ctx) {
        auto &h = host();
        const Config &cfg = config_.get();
        const atoll_camera &cam = ctx.camera();
        const float near_d = float(cfg.near), far_d = float(cfg.far);
        const float lo = float(cfg.min_level), hi = float(cfg.max_level);
        if (far_d <= near_d || lo > hi) {
            // Rendered, not refused (a closed surface either way), but never silently: say once
            // per setting what the GLSL library does with it.
            const std::string key = std::to_string(near_d) + "|" + std::to_string(far_d) + "|" + std::to_string(lo) +
                                    "|" + std::to_string(hi);
            if (key != warned_) {
                warned_ = key;
                if (far_d <= near_d)
                    h.warn("tessellation: far (" + std::to_string(far_d) + ") is not beyond near (" +
                           std::to_string(near_d) +
                           "): the distance metric steps from max_level to min_level at "
                           "near instead of ramping; set far > near for a ramp");
                if (lo > hi)
                    h.warn("tessellation: min_level (" + std::to_string(lo) + ") is above max_level (" +
                           std::to_string(hi) + "): every factor is min_level; lower min_level or raise max_level");
            }
        }
        tess::PolicyData p{};
        p.header = glm::uvec4(tess::k_layout_version, uint32_t(cfg.metric), uint32_t(cfg.partition), 0u);
        p.levels = glm::vec4(lo, std::min(hi, gl_max_), gl_max_, 0.0f);
        p.distance = glm::vec4(near_d, far_d, 0.0f, 0.0f);
        // Focal length in pixels from the projection's y scale (1 / tan(fov / 2)).
        const float focal = 0.5f * float(ctx.height()) * cam.projection[5];
        p.screen = glm::vec4(float(cfg.target_pixels), focal, float(ctx.width()), float(ctx.height()));
        p.eye = glm::vec4(cam.position[0], cam.position[1], cam.position[2], 0.0f);
        const GLuint buffer = ctx.buffer(tess::k_resource);
        if (!buffer)
            throw atl::Error("tessellation.policy: the host gave no buffer for 'tessellation.policy'; update the host");
        glNamedBufferSubData(buffer, 0, tess::k_bytes, &p);
        policy_ = p;
        buffer_ = buffer;
        published_ = true;
    }

    GLuint build(const char *fragment, const std::string &defines) {
        return host().build_program({{ATOLL_STAGE_VERTEX, "shaders/quad.vert"},
                                     {ATOLL_STAGE_TESS_CONTROL, "shaders/quad.tesc"},
                                     {ATOLL_STAGE_TESS_EVALUATION, "shaders/quad.tese"},
                                     {ATOLL_STAGE_FRAGMENT, fragment}},
                                    tess::defines(policy_) + defines);
    }

    void draw(const atoll_camera &cam, GLuint program, bool lit) {
        const Config &cfg = config_.get();
        if (!vao_) glCreateVertexArrays(1, &vao_);
        auto loc = [&](const char *n) { return glGetUniformLocation(program, n); };
        const glm::mat4 vp = glm::make_mat4(cam.projection) * glm::make_mat4(cam.view);
        const int patches = int(cfg.patches);
        const auto c = cfg.center;
        glProgramUniformMatrix4fv(program, loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
        glProgramUniform1i(program, loc("u_patches"), patches);
        glProgramUniform1f(program, loc("u_size"), float(cfg.size));
        glProgramUniform3f(program, loc("u_center"), c[0], c[1], c[2]);
        glProgramUniform2f(program, loc("u_bump"), float(cfg.bump_height), float(cfg.bump_waves));
        glProgramUniform1i(program, loc("u_cull"), cfg.cull);
        // The bumps' largest curvature: the Hessian of A sin(kx) sin(kz) has eigenvalues of at
        // most sqrt(2) A k^2 (k in radians per world unit), for the deviation metric.
        const double size = cfg.size;
        const double k = size > 0.0 ? 2.0 * 3.14159265358979 * cfg.bump_waves / size : 0.0;
        glProgramUniform1f(program, loc("u_curvature"), float(std::sqrt(2.0) * cfg.bump_height * k * k));
        const bool wire = cfg.wireframe;
        if (lit) {
            auto set3 = [&](const char *name, std::array<float, 3> v) {
                glProgramUniform3f(program, loc(name), v[0], v[1], v[2]);
            };
            set3("u_albedo", cfg.color);
            set3("u_eye", {cam.position[0], cam.position[1], cam.position[2]});
            set3("u_to_light", atl::lighting::k_default_sun_direction);
            set3("u_light_color", atl::lighting::k_default_sun_color);
            set3("u_ambient", atl::lighting::k_default_ambient);
            glProgramUniform1i(program, loc("u_wireframe"), wire);
            set3("u_wire_color", cfg.wire_color);
        }
        glUseProgram(program);
        glBindVertexArray(vao_);
        glBindBufferBase(GL_UNIFORM_BUFFER, tess::k_binding, buffer_);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glDisable(GL_CULL_FACE); // seen from below as well
        // The polygon mode is left as found: the viewer's wireframe sets it for the whole frame.
        GLint found_mode[2] = {GL_FILL, GL_FILL};
        glGetIntegerv(GL_POLYGON_MODE, found_mode);
        if (lit && wire) glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
        tess::draw_patches(policy_, uint32_t(patches * patches));
        glPolygonMode(GL_FRONT_AND_BACK, static_cast<GLenum>(found_mode[0]));
        tess::Policy::unbind();
        glBindVertexArray(0);
        glUseProgram(0);
    }

    mutable atl::Settings<Config> config_;
    float gl_max_ = 64.0f;
    tess::PolicyData policy_{};
    GLuint buffer_ = 0;
    bool published_ = false;
    std::string warned_;
    GLuint vao_ = 0;
    GLuint depth_programs_[3] = {};
    atl::lighting::Variants variants_[3]; // by partition mode: the spacing is a layout qualifier
    atl::lighting::Bindings bindings_;
};

} // namespace

ATOLL_PLUGIN(Tessellation)
