// Lit torus: a third-party geometry plugin lit and shadowed by whatever lighting plugin the
// scene loads, through the installed SDK's lit-geometry contract only (atoll/lighting.hpp and
// the GLSL library beside it). It knows no other plugin: without a lighting plugin it shades
// with a default sun, with one it is lit by every light, casts shadows and receives them.
// `brdf` chooses the SDK's physically based BRDF (atoll/brdf.glsl) over Blinn-Phong.
#include "atoll/gl.hpp"
#include "atoll/lighting.hpp"
#include "atoll/settings.hpp"

#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace {

struct Shape {
    std::array<float, 3> position, color;
    float major_radius, minor_radius, tilt_degrees, metallic, roughness;
    bool casts_shadows, brdf;
};

std::vector<atl::Setting<Shape>> settings() {
    using atl::setting;
    return {
        setting(&Shape::position,
                atl::vec3_param("position", ATOLL_PARAM_VEC3, {0, 2, 0}, -1e6, 1e6, "Centre, world units.")),
        setting(&Shape::major_radius,
                atl::float_param("major_radius", 1.5, 1e-3, 1e4, "From the centre to the middle of the tube.")),
        setting(&Shape::minor_radius, atl::float_param("minor_radius", 0.5, 1e-3, 1e4, "Radius of the tube.")),
        setting(&Shape::tilt_degrees,
                atl::float_param("tilt_degrees", 60, -180, 180, "Rotation about the x axis; 0 lies flat.")),
        setting(&Shape::color, atl::vec3_param("color", ATOLL_PARAM_COLOR, {0.9f, 0.6f, 0.2f}, 0, 64, "Albedo.")),
        setting(&Shape::casts_shadows,
                atl::bool_param("casts_shadows", true, "Drawn into the lighting plugin's shadow maps.")),
        setting(&Shape::brdf, atl::bool_param("brdf", false,
                                              "Shade with the physically based BRDF (metallic, roughness) instead "
                                              "of Blinn-Phong.")),
        setting(&Shape::metallic, atl::float_param("metallic", 0, 0, 1, "With brdf: 0 dielectric .. 1 metal.")),
        setting(&Shape::roughness,
                atl::float_param("roughness", 0.5, 0, 1, "With brdf: perceptual roughness, 0 mirror .. 1.")),
    };
}

class Torus final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {
            "com.example.torus", "Lit torus", 1, 0, 0, "A torus lit and shadowed through the SDK's lighting contract."};
    }

    explicit Torus(atl::Host &host) : Plugin(host), shape_(host, settings()) {
        atl::load_gl(host);
        build_mesh();
        depth_program_ = host.build_program(
            {{ATOLL_STAGE_VERTEX, "shaders/torus.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/depth.frag"}});

        // The contract's resources as optional reads: ordered after the lighting plugin's
        // passes when one is loaded, ignored when none is.
        atl::PassSpec spec{"torus.draw", {"scene.color", "scene.depth"}, {"scene.color", "scene.depth"}};
        spec.optional_reads = atl::lighting::k_optional_reads;
        host.add_pass(spec, [this](const atl::PassContext &ctx) {
            const auto config = atl::lighting::features(ctx);
            // One set of variants per reflection model: TORUS_BRDF picks atoll_shade_brdf.
            const bool brdf = shape_.get().brdf;
            const GLuint program = variants_[brdf].get(config, [&](const std::string &defines) {
                return this->host().build_program(
                    {{ATOLL_STAGE_VERTEX, "shaders/torus.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/torus.frag"}},
                    brdf ? defines + "#define TORUS_BRDF 1\n" : defines);
            });
            bindings_.bind(ctx, config); // refuses a light list of another layout version
            // The pass turns on what it needs and turns it off again (the GL state contract); in
            // the shadow pass the host depth-tests the drawable itself.
            glEnable(GL_DEPTH_TEST);
            draw(ctx.camera(), program, true);
            glDisable(GL_DEPTH_TEST);
            bindings_.unbind();
        });
        // The shadow pass draws every depth-phase drawable with the light's camera; the box lets
        // it fit the shadow volume to what casts.
        host.add_drawable(
            "torus.caster", ATOLL_PHASE_DEPTH,
            [this](const atoll_draw_context &dc) { draw(*dc.camera, depth_program_, false); }, {}, {}, 0,
            [this](const atoll_draw_context &, auto &mn, auto &mx) { return bounds(mn, mx); });
    }

    ~Torus() override {
        glDeleteVertexArrays(1, &vao_);
        glDeleteBuffers(1, &vbo_);
        glDeleteBuffers(1, &ibo_);
        glDeleteProgram(depth_program_);
    }

private:
    // A unit-free torus in the xz plane: the radii are applied per vertex in the shader, so a
    // parameter change never re-uploads the mesh.
    void build_mesh() {
        const int rings = 48, sides = 24;
        std::vector<float> v; // angle around the ring, angle around the tube
        std::vector<uint32_t> idx;
        for (int r = 0; r <= rings; ++r)
            for (int s = 0; s <= sides; ++s)
                v.insert(v.end(), {2 * glm::pi<float>() * float(r) / rings, 2 * glm::pi<float>() * float(s) / sides});
        for (int r = 0; r < rings; ++r)
            for (int s = 0; s < sides; ++s) {
                const uint32_t a = uint32_t(r * (sides + 1) + s), b = a + sides + 1;
                idx.insert(idx.end(), {a, b, a + 1, a + 1, b, b + 1});
            }
        count_ = GLsizei(idx.size());
        glCreateBuffers(1, &vbo_);
        glNamedBufferStorage(vbo_, GLsizeiptr(v.size() * sizeof(float)), v.data(), 0);
        glCreateBuffers(1, &ibo_);
        glNamedBufferStorage(ibo_, GLsizeiptr(idx.size() * sizeof(uint32_t)), idx.data(), 0);
        glCreateVertexArrays(1, &vao_);
        glVertexArrayVertexBuffer(vao_, 0, vbo_, 0, 2 * sizeof(float));
        glVertexArrayElementBuffer(vao_, ibo_);
        glEnableVertexArrayAttrib(vao_, 0);
        glVertexArrayAttribFormat(vao_, 0, 2, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(vao_, 0, 0);
    }

    glm::mat4 model(const Shape &s) const {
        return glm::rotate(glm::translate(glm::mat4(1), glm::vec3(s.position[0], s.position[1], s.position[2])),
                           glm::radians(s.tilt_degrees), glm::vec3(1, 0, 0));
    }

    // A conservative world box: the rotated box of the torus's own box.
    bool bounds(std::array<float, 3> &mn, std::array<float, 3> &mx) {
        const Shape &s = shape_.get();
        if (!s.casts_shadows) return false; // nothing to draw into the maps
        const float R = s.major_radius, r = s.minor_radius;
        const glm::mat4 m = model(s);
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        for (int k = 0; k < 8; ++k) {
            const glm::vec3 c((k & 1 ? 1.f : -1.f) * (R + r), (k & 2 ? 1.f : -1.f) * r, (k & 4 ? 1.f : -1.f) * (R + r));
            const glm::vec3 w = glm::vec3(m * glm::vec4(c, 1));
            lo = glm::min(lo, w), hi = glm::max(hi, w);
        }
        for (int k = 0; k < 3; ++k) mn[size_t(k)] = lo[k], mx[size_t(k)] = hi[k];
        return true;
    }

    void draw(const atoll_camera &cam, GLuint program, bool lit) {
        const Shape &s = shape_.get();
        if (!lit && !s.casts_shadows) return;
        auto loc = [&](const char *n) { return glGetUniformLocation(program, n); };
        const glm::mat4 vp = glm::make_mat4(cam.projection) * glm::make_mat4(cam.view), m = model(s);
        glProgramUniformMatrix4fv(program, loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
        glProgramUniformMatrix4fv(program, loc("u_model"), 1, GL_FALSE, glm::value_ptr(m));
        glProgramUniform2f(program, loc("u_radii"), s.major_radius, s.minor_radius);
        if (lit) {
            glProgramUniform3f(program, loc("u_albedo"), s.color[0], s.color[1], s.color[2]);
            glProgramUniform3f(program, loc("u_eye"), cam.position[0], cam.position[1], cam.position[2]);
            glProgramUniform1f(program, loc("u_metallic"), s.metallic);
            glProgramUniform1f(program, loc("u_roughness"), s.roughness);
        }
        glUseProgram(program);
        glBindVertexArray(vao_);
        glEnable(GL_CULL_FACE); // a closed surface: back faces are never seen
        glDrawElements(GL_TRIANGLES, count_, GL_UNSIGNED_INT, nullptr);
        glDisable(GL_CULL_FACE);
        glBindVertexArray(0);
        glUseProgram(0);
    }

    atl::Settings<Shape> shape_;
    GLuint vao_ = 0, vbo_ = 0, ibo_ = 0, depth_program_ = 0;
    GLsizei count_ = 0;
    atl::lighting::Variants variants_[2]; // Blinn-Phong, the BRDF
    atl::lighting::Bindings bindings_;
};

} // namespace

ATOLL_PLUGIN(Torus)
