// Primitives: any number of boxes, spheres and planes (entity kinds), each placed by parameters; lit
// by the lighting plugin when a scene has one (else a default sun) and drawn into shadow maps
// through a depth-phase drawable. Simple geometry for scenes and for other plugins' tests.
#include "atoll/gl.hpp"
#include "atoll/lighting.hpp"
#include "atoll/settings.hpp"

#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace {

struct Mesh {
    GLint first = 0; // first index
    GLsizei count = 0;
};

class Primitives final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.primitives",
                "Primitives",
                2,
                0,
                0,
                "Any number of boxes, spheres and planes placed by parameters; lit and casting shadows.",
                {},
                {"geometry"}};
    }

    explicit Primitives(atl::Host &host)
        : Plugin(host), kinds_{kind(host, k_box), kind(host, k_sphere), kind(host, k_plane)},
          settings_(host, {atl::setting(&Settings::bob_period, atl::float_param("bob_period", 2.0, 1e-3, 1e6,
                                                                                "Seconds per bobbing cycle."))}) {
        atl::load_gl(host);
        build_meshes();
        depth_program_ = host.build_program(
            {{ATOLL_STAGE_VERTEX, "shaders/primitives.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/depth.frag"}});
        atl::PassSpec spec{
            "primitives.draw", {"scene.color", "scene.depth"}, {"scene.color", "scene.depth"}, ATOLL_PASS_GEOMETRY};
        spec.order = 10; // after the terrain, which draws at 0: both depth-test against each other
        spec.optional_reads = atl::lighting::k_optional_reads;
        host.add_pass(spec, [this](const atl::PassContext &ctx) {
            const auto f = atl::lighting::features(ctx);
            const GLuint program = variants_.get(f, [&](const std::string &defines) {
                return this->host().build_program({{ATOLL_STAGE_VERTEX, "shaders/primitives.vert"},
                                                   {ATOLL_STAGE_FRAGMENT, "shaders/primitives.frag"}},
                                                  defines);
            });
            bindings_.bind(ctx, f);
            draw(ctx.camera(), program, true, ctx.time(), k_all);
            glDisable(GL_DEPTH_TEST); // draw() enables it, as drawables are depth-tested
            bindings_.unbind();
        });
        // Still and bobbing shapes are two drawables, so only the bobbing ones (when there are
        // any) make the shadow maps re-render every frame: the animated one draws nothing, and
        // says so through its bounds, while every amplitude is 0.
        host.add_drawable(
            "primitives.shapes", ATOLL_PHASE_DEPTH,
            [this](const atoll_draw_context &dc) { draw(*dc.camera, depth_program_, false, dc.time, k_still); }, {}, {},
            0, [this](const atoll_draw_context &dc, auto &mn, auto &mx) { return bounds(dc.time, k_still, mn, mx); });
        host.add_drawable(
            "primitives.animated", ATOLL_PHASE_DEPTH,
            [this](const atoll_draw_context &dc) { draw(*dc.camera, depth_program_, false, dc.time, k_bobbing); }, {},
            {}, ATOLL_DRAWABLE_ANIMATED,
            [this](const atoll_draw_context &dc, auto &mn, auto &mx) { return bounds(dc.time, k_bobbing, mn, mx); });
    }

    ~Primitives() override {
        glDeleteVertexArrays(1, &vao_);
        glDeleteBuffers(1, &vbo_);
        glDeleteBuffers(1, &ibo_);
        glDeleteProgram(depth_program_);
    }

private:
    enum Type { k_box, k_sphere, k_plane };
    // One entity's parameters: a box's size is its edge lengths, a sphere's extent its radius,
    // a plane's its edge length.
    struct Declared {
        std::array<float, 3> position, size, color;
        double extent, bob;
    };
    struct Settings {
        double bob_period;
    };
    static atl::Entities<Declared> kind(atl::Host &host, Type t) {
        static const char *const names[] = {"box", "sphere", "plane"};
        static const char *const what[] = {"An axis-aligned box.", "A sphere.",
                                           "A square, horizontal plane (seen from both sides)."};
        const std::array<float, 3> colors[] = {{0.8f, 0.3f, 0.25f}, {0.85f, 0.85f, 0.8f}, {0.55f, 0.6f, 0.5f}};
        std::vector<atl::Setting<Declared>> list = {
            atl::setting(&Declared::position, atl::vec3_param("position", ATOLL_PARAM_VEC3, {0, 1, 0}, 0, 0,
                                                              "Centre, world units.", ATOLL_PARAM_NO_RANGE))};
        if (t == k_box)
            list.push_back(atl::setting(&Declared::size,
                                        atl::vec3_param("size", ATOLL_PARAM_VEC3, {2, 2, 2}, 0, 1e6, "Edge lengths.")));
        else if (t == k_sphere)
            list.push_back(atl::setting(&Declared::extent, atl::float_param("radius", 1.0, 0.0, 1e6, "Radius.")));
        else list.push_back(atl::setting(&Declared::extent, atl::float_param("size", 40.0, 0.0, 1e6, "Edge length.")));
        list.push_back(
            atl::setting(&Declared::color, atl::vec3_param("color", ATOLL_PARAM_COLOR, colors[t], 0, 64, "Albedo.")));
        if (t != k_plane)
            list.push_back(atl::setting(
                &Declared::bob,
                atl::float_param("bob", 0.0, 0.0, 1e6,
                                 "Vertical bobbing amplitude, world units (0 = still): an animated shadow caster.")));
        return atl::Entities<Declared>(host, names[t], 4096, what[t], std::move(list));
    }
    // One entity as drawn: what its parameters say, read once per change of them.
    struct Shape {
        Type type;
        glm::vec3 center, half, color;
        double bob;
    };
    enum Which : unsigned { k_still = 1, k_bobbing = 2, k_all = 3 };

    // The shapes that draw something, cached on the parameters' generation (which entity edits
    // move on too). A zero size is left out: it would make the normal matrix singular (NaN).
    const std::vector<Shape> &shapes() const {
        uint64_t generation = 0; // each kind's only grows, so the sum moves when any does
        for (auto &k : kinds_) generation += k.generation();
        if (shapes_valid_ && shapes_generation_ == generation) return shapes_;
        shapes_.clear();
        for (int t = 0; t < 3; ++t)
            for (const auto &e : kinds_[t].get()) {
                const Declared &d = e.value;
                Shape s{Type(t), vec(d.position), {}, vec(d.color), t != k_plane ? d.bob : 0.0};
                const float extent = float(d.extent);
                if (t == k_box) s.half = 0.5f * vec(d.size);
                else if (t == k_sphere) s.half = glm::vec3(extent);
                else s.half = glm::vec3(0.5f * extent, 0.0f, 0.5f * extent);
                const bool flat_ok = t == k_plane;
                if (!(s.half.x > 0 && s.half.z > 0 && (flat_ok || s.half.y > 0))) continue;
                shapes_.push_back(s);
            }
        shapes_generation_ = generation;
        shapes_valid_ = true;
        return shapes_;
    }

    // The shape's centre at `time`: the phase wraps per cycle in double, so hours of running
    // keep float precision.
    glm::vec3 place(const Shape &s, double time) const {
        if (s.bob <= 0) return s.center;
        const double cycles = time / settings_.get().bob_period;
        const float y = float(s.bob * std::sin(2.0 * glm::pi<double>() * (cycles - std::floor(cycles))));
        return s.center + glm::vec3(0, y, 0);
    }
    static bool wanted(const Shape &s, unsigned which) { return (which & (s.bob > 0 ? k_bobbing : k_still)) != 0; }

    bool bounds(double time, unsigned which, std::array<float, 3> &mn, std::array<float, 3> &mx) const {
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        bool any = false;
        for (const auto &s : shapes()) {
            if (!wanted(s, which)) continue;
            const glm::vec3 c = place(s, time);
            lo = glm::min(lo, c - s.half), hi = glm::max(hi, c + s.half), any = true;
        }
        for (int k = 0; k < 3; ++k) mn[size_t(k)] = lo[k], mx[size_t(k)] = hi[k];
        return any;
    }

    // Unit shapes centred at the origin: a cube of edge 1, a sphere of radius 1, a 1x1 quad at y 0.
    void build_meshes() {
        std::vector<float> v; // position, normal
        std::vector<uint32_t> idx;
        auto vertex = [&](glm::vec3 p, glm::vec3 n) {
            v.insert(v.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
            return uint32_t(v.size() / 6 - 1);
        };
        auto quad = [&](glm::vec3 c, glm::vec3 u, glm::vec3 w) { // counter-clockwise around n = u x w
            const glm::vec3 n = glm::normalize(glm::cross(u, w));
            const uint32_t a = vertex(c - u - w, n), b = vertex(c + u - w, n), e = vertex(c + u + w, n),
                           d = vertex(c - u + w, n);
            idx.insert(idx.end(), {a, b, e, a, e, d});
        };
        const glm::vec3 X(0.5f, 0, 0), Y(0, 0.5f, 0), Z(0, 0, 0.5f);
        box_.first = GLint(idx.size());
        quad(X, -Z, Y), quad(-X, Z, Y), quad(Y, Z, X), quad(-Y, X, Z), quad(Z, X, Y), quad(-Z, -X, Y);
        box_.count = GLsizei(idx.size()) - box_.first;
        sphere_.first = GLint(idx.size());
        const int seg = 32, rings = 16;
        const uint32_t base = uint32_t(v.size() / 6);
        for (int r = 0; r <= rings; ++r)
            for (int s = 0; s <= seg; ++s) {
                const float th = glm::pi<float>() * float(r) / float(rings),
                            ph = 2.0f * glm::pi<float>() * float(s) / float(seg);
                const glm::vec3 p(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
                vertex(p, p);
            }
        for (int r = 0; r < rings; ++r)
            for (int s = 0; s < seg; ++s) {
                const uint32_t a = base + uint32_t(r * (seg + 1) + s), b = a + uint32_t(seg + 1);
                idx.insert(idx.end(), {a, a + 1, b, a + 1, b + 1, b});
            }
        sphere_.count = GLsizei(idx.size()) - sphere_.first;
        plane_.first = GLint(idx.size());
        quad(glm::vec3(0), Z, X);
        plane_.count = GLsizei(idx.size()) - plane_.first;

        glCreateBuffers(1, &vbo_);
        glNamedBufferStorage(vbo_, GLsizeiptr(v.size() * sizeof(float)), v.data(), 0);
        glCreateBuffers(1, &ibo_);
        glNamedBufferStorage(ibo_, GLsizeiptr(idx.size() * sizeof(uint32_t)), idx.data(), 0);
        glCreateVertexArrays(1, &vao_);
        glVertexArrayVertexBuffer(vao_, 0, vbo_, 0, 6 * sizeof(float));
        glVertexArrayElementBuffer(vao_, ibo_);
        for (GLuint a = 0; a < 2; ++a) {
            glEnableVertexArrayAttrib(vao_, a);
            glVertexArrayAttribFormat(vao_, a, 3, GL_FLOAT, GL_FALSE, a * 3 * sizeof(float));
            glVertexArrayAttribBinding(vao_, a, 0);
        }
    }

    static glm::vec3 vec(const std::array<float, 3> &a) { return {a[0], a[1], a[2]}; }

    void draw(const atoll_camera &cam, GLuint program, bool lit, double time, unsigned which) {
        auto loc = [&](const char *n) { return glGetUniformLocation(program, n); };
        const glm::mat4 vp = glm::make_mat4(cam.projection) * glm::make_mat4(cam.view);
        glProgramUniformMatrix4fv(program, loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
        if (lit) {
            glProgramUniform3f(program, loc("u_eye"), cam.position[0], cam.position[1], cam.position[2]);
            glProgramUniform3fv(program, loc("u_to_light"), 1, atl::lighting::k_default_sun_direction.data());
            glProgramUniform3fv(program, loc("u_light_color"), 1, atl::lighting::k_default_sun_color.data());
            glProgramUniform3fv(program, loc("u_ambient"), 1, atl::lighting::k_default_ambient.data());
        }
        glUseProgram(program);
        glBindVertexArray(vao_);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glDisable(GL_CULL_FACE); // the ground plane is seen from both sides
        auto one = [&](const Mesh &m, const glm::mat4 &model, glm::vec3 albedo) {
            const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(model)));
            glProgramUniformMatrix4fv(program, loc("u_model"), 1, GL_FALSE, glm::value_ptr(model));
            glProgramUniformMatrix3fv(program, loc("u_normal_matrix"), 1, GL_FALSE, glm::value_ptr(nm));
            if (lit) glProgramUniform3f(program, loc("u_albedo"), albedo.x, albedo.y, albedo.z);
            glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT,
                           reinterpret_cast<const void *>(uintptr_t(m.first) * sizeof(uint32_t)));
        };
        const Mesh *meshes[] = {&box_, &sphere_, &plane_};
        for (const auto &s : shapes()) {
            if (!wanted(s, which)) continue;
            // The unit box has edge 1, the unit sphere radius 1, the unit plane edge 1.
            const glm::vec3 scale = s.type == k_sphere ? s.half
                                    : s.type == k_box  ? 2.0f * s.half
                                                       : glm::vec3(2.0f * s.half.x, 1, 2.0f * s.half.z);
            one(*meshes[s.type], glm::scale(glm::translate(glm::mat4(1), place(s, time)), scale), s.color);
        }
        glBindVertexArray(0);
        glUseProgram(0);
    }

    mutable atl::Entities<Declared> kinds_[3];
    mutable atl::Settings<Settings> settings_;
    mutable std::vector<Shape> shapes_;
    mutable uint64_t shapes_generation_ = 0;
    mutable bool shapes_valid_ = false;
    Mesh box_, sphere_, plane_;
    GLuint vao_ = 0, vbo_ = 0, ibo_ = 0, depth_program_ = 0;
    atl::lighting::Variants variants_;
    atl::lighting::Bindings bindings_;
};

} // namespace

ATOLL_PLUGIN(Primitives)
