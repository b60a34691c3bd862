// Depth of field: reads scene.color and scene.depth (read-only, so it runs after all geometry,
// blended water included) and writes post.color, the HDR image after the effect, for the tone
// mapper or the host to show. Two modes: the reference scene's blend of sharp and blurred by
// window-depth difference (depth_blend), and a thin lens's circle of confusion on linear depth.
// The blur is a separable Gaussian gathered per pixel, at full or half resolution, with discrete
// or bilinear taps.
#include "atoll/gl.hpp"
#include "atoll/settings.hpp"

#include "atoll/glsl.hpp"
#define ATOLL_FN inline
namespace atl::glsl {
#include "shaders/dof.glsl"
}
#undef ATOLL_FN

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace {

const char *const k_modes[] = {"depth_blend", "thin_lens", nullptr};
const char *const k_mode_aliases[] = {"seed", "depth_blend", nullptr}; // older scene files' names
const char *const k_blend_scale_aliases[] = {"seed_scale", nullptr};
const char *const k_resolutions[] = {"full", "half", nullptr};
const char *const k_taps[] = {"discrete", "bilinear", nullptr};
enum Mode { k_depth_blend = 0, k_thin_lens = 1 };
const double k_second_choice[] = {1}; // what sweeping a two-choice knob measures against the first

struct Lens {
    int mode;
    double sigma, focus_u, focus_v, blend_scale, aperture_mm, focal_length_mm, focus_distance;
    bool autofocus;
    double autofocus_time;
    int resolution, taps;
};

atoll_param_desc knob(const char *name, const char *const *names, const char *description) {
    return atl::quality_knob(atl::enum_param(name, names, 0, description), 0, k_second_choice);
}

std::vector<atl::Setting<Lens>> settings() {
    return {
        atl::setting(
            &Lens::mode,
            atl::enum_param(
                "mode", k_modes, k_thin_lens,
                "depth_blend: blend sharp and blurred by |focus depth - depth| * blend_scale on window depth; "
                "thin_lens: circle of confusion from aperture, focal length and focus distance on linear depth.",
                k_mode_aliases)),
        atl::setting(&Lens::sigma,
                     atl::float_param(
                         "sigma", 6.0, 0.0, 1000.0,
                         "depth_blend: the Gaussian's sigma in output pixels; thin_lens: the largest sigma drawn.")),
        atl::setting(&Lens::focus_u,
                     atl::float_param("focus_u", 0.5, 0.0, 1.0,
                                      "Where focus is measured (depth_blend, autofocus): 0 left edge, 1 right edge.")),
        atl::setting(
            &Lens::focus_v,
            atl::float_param(
                "focus_v", 0.5, 0.0, 1.0,
                "Where focus is measured: 0 bottom edge, 1 top edge (the reference scene used 1, usually sky).")),
        atl::setting(&Lens::blend_scale,
                     atl::renamed_from(atl::float_param("blend_scale", 300.0, 0.0, 1e6,
                                                        "depth_blend: factor on the window-depth difference."),
                                       k_blend_scale_aliases)),
        atl::setting(
            &Lens::aperture_mm,
            atl::float_param("aperture_mm", 25.0, 0.0, 10000.0,
                             "thin_lens: aperture diameter in millimetres (focal length / f-number); 0 is a pinhole.")),
        atl::setting(&Lens::focal_length_mm, atl::float_param("focal_length_mm", 50.0, 1.0, 10000.0,
                                                              "thin_lens: focal length in millimetres.")),
        atl::setting(&Lens::focus_distance,
                     atl::float_param("focus_distance", 10.0, 0.001, 1e7,
                                      "thin_lens: distance in focus, metres (unless autofocus).")),
        atl::setting(&Lens::autofocus,
                     atl::bool_param("autofocus", false,
                                     "thin_lens: focus on the depth at (focus_u, focus_v), smoothed over time.")),
        atl::setting(&Lens::autofocus_time,
                     atl::float_param("autofocus_time", 0.25, 0.0, 60.0,
                                      "Time constant of the autofocus in seconds; 0 jumps at once.")),
        atl::setting(&Lens::resolution,
                     knob("resolution", k_resolutions,
                          "Resolution of the blur: full, or half (a quarter of the pixels, upsampled).")),
        atl::setting(&Lens::taps,
                     knob("taps", k_taps, "discrete: one fetch per tap; bilinear: two taps per linear fetch.")),
    };
}

class DepthOfField final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.dof",
                "Depth of field",
                1,
                0,
                0,
                "Depth-blend and thin-lens depth of field: scene.color and scene.depth to post.color.",
                {},
                {"dof"}};
    }

    explicit DepthOfField(atl::Host &host) : Plugin(host), lens_(host, settings()) {
        atl::load_gl(host);
        glCreateVertexArrays(1, &vao_);

        host.add_resource("dof.coc", ATOLL_FORMAT_RGBA16F);
        host.add_resource("dof.blur_h", ATOLL_FORMAT_RGBA16F);
        host.add_resource("dof.blur", ATOLL_FORMAT_RGBA16F);
        host.add_resource("dof.half_color", ATOLL_FORMAT_RGBA16F, 0.5f);
        host.add_resource("dof.half_coc", ATOLL_FORMAT_RGBA16F, 0.5f);
        host.add_resource("dof.half_h", ATOLL_FORMAT_RGBA16F, 0.5f);
        host.add_resource("dof.half", ATOLL_FORMAT_RGBA16F, 0.5f);
        host.add_resource("post.color", ATOLL_FORMAT_RGBA16F);
        atl::PassSpec coc{"dof.coc", {"scene.depth"}, {"dof.coc"}};
        coc.enabled = [this] { return blurs() && !half(); };
        host.add_pass(coc, [this](const atl::PassContext &ctx) {
            const GLuint program = this->program("shaders/coc.frag");
            set_lens_uniforms(program, ctx);
            draw(program);
        });
        // At half resolution the colour and the coc are brought to half size first, once: the
        // blur's taps then fetch texels of quarter-size images (half_prepare.frag).
        atl::PassSpec prepare{"dof.half_prepare", {"scene.color", "scene.depth"}, {"dof.half_color", "dof.half_coc"}};
        prepare.enabled = [this] { return blurs() && half(); };
        host.add_pass(prepare, [this](const atl::PassContext &ctx) {
            const GLuint program = this->program("shaders/half_prepare.frag");
            set_lens_uniforms(program, ctx);
            glBindTextureUnit(0, ctx.texture("scene.color"));
            draw(program);
        });
        add_blur_pass("dof.blur_h", {"scene.color", "scene.depth", "dof.coc"}, "dof.blur_h", false, true);
        add_blur_pass("dof.blur_v", {"dof.blur_h", "scene.depth", "dof.coc"}, "dof.blur", false, false);
        add_blur_pass("dof.half_h", {"dof.half_color", "scene.depth", "dof.half_coc"}, "dof.half_h", true, true);
        add_blur_pass("dof.half_v", {"dof.half_h", "scene.depth", "dof.half_coc"}, "dof.half", true, false);
        atl::PassSpec composite{"dof.composite", {"scene.color", "scene.depth"}, {"post.color"}};
        composite.optional_reads = {"dof.blur", "dof.half"};
        host.add_pass(composite, [this](const atl::PassContext &ctx) { draw_composite(ctx); });
    }

    ~DepthOfField() override {
        glDeleteVertexArrays(1, &vao_);
        for (const auto &[_, p] : programs_) glDeleteProgram(p);
    }

private:
    // Whether any pixel can be blurred: a zero sigma or a pinhole leaves the blur passes out of
    // the frame graph, and the composite copies the sharp image.
    bool blurs() const {
        const Lens &s = lens_.get();
        if (s.sigma <= 0.0) return false;
        return s.mode == k_depth_blend ? s.blend_scale > 0.0 : s.aperture_mm > 0.0;
    }
    bool half() const { return lens_.get().resolution == 1; }

    // A full-screen program with the mode compiled in (llvmpipe runs both sides of a branch on
    // a uniform: the composite paid for the depth blend in thin-lens mode), built on first use,
    // so a scene compiles only the mode and resolution it draws.
    GLuint program(const char *fragment, const char *extra = "") {
        const std::string defines = "#define DOF_MODE " + std::to_string(lens_.get().mode) + "\n" + extra;
        GLuint &p = programs_[fragment + defines];
        if (!p)
            p = host().build_program({{ATOLL_STAGE_VERTEX, "atoll/fullscreen.vert"}, {ATOLL_STAGE_FRAGMENT, fragment}},
                                     defines);
        return p;
    }

    void add_blur_pass(const char *name, std::vector<std::string> reads, const char *write, bool half_res, bool first) {
        atl::PassSpec spec{name, std::move(reads), {write}};
        spec.enabled = [this, half_res] { return blurs() && half() == half_res; };
        host().add_pass(spec,
                        [this, half_res, first](const atl::PassContext &ctx) { draw_blur(ctx, half_res, first); });
    }

    // Focus distance for this frame: the parameter, or the depth under the focus point eased
    // towards with time constant autofocus_time. One texel read back per frame.
    void update_focus(const atl::PassContext &ctx) {
        const Lens &s = lens_.get();
        if (!s.autofocus) {
            focus_ = static_cast<float>(s.focus_distance);
            have_focus_ = false; // autofocus, once on, starts from the depth it finds
            return;
        }
        if (have_focus_ && ctx.frame() == focus_frame_) return; // read once a frame, not once a pass
        focus_frame_ = ctx.frame();
        const atoll_camera &cam = ctx.camera();
        const uint32_t depth = ctx.texture("scene.depth");
        const uint32_t w = ctx.raw().output_width, h = ctx.raw().output_height;
        const auto x = static_cast<GLint>(std::min<double>(w - 1, std::floor(s.focus_u * w)));
        const auto y = static_cast<GLint>(std::min<double>(h - 1, std::floor(s.focus_v * h)));
        float d = 1.0f;
        glGetTextureSubImage(depth, 0, x, y, 0, 1, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, sizeof d, &d);
        const float target = atl::glsl::dof_linear_depth(d, cam.near_plane, cam.far_plane);
        focus_ = have_focus_ ? atl::glsl::dof_focus_ease(focus_, target, static_cast<float>(ctx.time() - focus_time_),
                                                         static_cast<float>(s.autofocus_time))
                             : target;
        focus_time_ = ctx.time();
        have_focus_ = true;
    }

    void set_lens_uniforms(GLuint program, const atl::PassContext &ctx) {
        update_focus(ctx);
        const Lens &s = lens_.get();
        const atoll_camera &cam = ctx.camera();
        auto f1 = [&](const char *name, double v) {
            glProgramUniform1f(program, glGetUniformLocation(program, name), static_cast<float>(v));
        };
        f1("u_sigma", s.sigma);
        glProgramUniform2f(program, glGetUniformLocation(program, "u_focus_uv"), static_cast<float>(s.focus_u),
                           static_cast<float>(s.focus_v));
        f1("u_blend_scale", s.blend_scale);
        f1("u_focus", focus_);
        f1("u_aperture", s.aperture_mm * 1e-3);
        f1("u_focal", s.focal_length_mm * 1e-3);
        f1("u_tan_half_fov", std::tan(0.5 * cam.fov_y_radians));
        f1("u_height", ctx.raw().output_height);
        f1("u_near", cam.near_plane);
        f1("u_far", cam.far_plane);
        glBindTextureUnit(1, ctx.texture("scene.depth"));
    }

    void draw_blur(const atl::PassContext &ctx, bool half_res, bool first) {
        const Lens &s = lens_.get();
        std::string defines = half_res ? "#define DOF_HALF_INPUTS 1\n" : "";
        // The thin lens's discrete taps at half resolution read each tap's depth from its colour.
        if (half_res && s.mode == k_thin_lens && s.taps == 0) defines += "#define DOF_DEPTH_IN_ALPHA 1\n";
        const GLuint program = this->program("shaders/blur.frag", defines.c_str());
        set_lens_uniforms(program, ctx);
        glProgramUniform2f(program, glGetUniformLocation(program, "u_direction"), first ? 1.0f : 0.0f,
                           first ? 0.0f : 1.0f);
        glProgramUniform1f(program, glGetUniformLocation(program, "u_dst_scale"), half_res ? 0.5f : 1.0f);
        glProgramUniform1i(program, glGetUniformLocation(program, "u_bilinear"), s.taps == 1);
        const char *source =
            half_res ? (first ? "dof.half_color" : "dof.half_h") : (first ? "scene.color" : "dof.blur_h");
        glBindTextureUnit(0, ctx.texture(source));
        glBindTextureUnit(3, ctx.texture(half_res ? "dof.half_coc" : "dof.coc"));
        draw(program);
        glBindTextureUnit(3, 0);
    }

    void draw_composite(const atl::PassContext &ctx) {
        const GLuint program = this->program("shaders/composite.frag");
        set_lens_uniforms(program, ctx);
        const uint32_t blurred = ctx.texture(half() ? "dof.half" : "dof.blur");
        glProgramUniform1i(program, glGetUniformLocation(program, "u_has_blur"), blurred != 0);
        // Half resolution cannot show a blur below about one full-res pixel: blend towards it.
        glProgramUniform1f(program, glGetUniformLocation(program, "u_full_sigma"), half() ? 1.0f : 0.01f);
        glBindTextureUnit(0, ctx.texture("scene.color"));
        glBindTextureUnit(2, blurred);
        draw(program);
        glBindTextureUnit(2, 0);
    }

    void draw(GLuint program) {
        glDisable(GL_DEPTH_TEST);
        glDisable(GL_BLEND);
        glUseProgram(program);
        glBindVertexArray(vao_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glBindVertexArray(0);
        glUseProgram(0);
        glBindTextureUnit(0, 0);
        glBindTextureUnit(1, 0);
    }

    mutable atl::Settings<Lens> lens_;       // read by the const queries the passes' enabled() ask
    std::map<std::string, GLuint> programs_; // by fragment shader and defines
    GLuint vao_ = 0;
    float focus_ = 10.0f;
    double focus_time_ = 0.0;
    uint64_t focus_frame_ = 0;
    bool have_focus_ = false;
};

} // namespace

ATOLL_PLUGIN(DepthOfField)
