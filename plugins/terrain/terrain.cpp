// Terrain: a grid displaced by a heightmap the host's image service reads, normals baked on
// the GPU by the shared height-field GLSL, shaded sand to grass to rock under a default sun.
#include "heightmap.hpp"
#include "atoll/gl.hpp"
#include "atoll/lighting.hpp"
#include "atoll/settings.hpp"
#include "atoll/tessellation.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <array>
#include <cmath>
#include <optional>
#include <sstream>
#include <tuple>
#include <vector>

namespace {

using atl::terrain::Encoding;

const char *const k_encodings[] = {"greyscale", "terrain_rgb", nullptr};
const char *const k_methods[] = {"cross_products", "central", "central_clamp", "analytic", nullptr};
const char *const k_method_aliases[] = {"seed", "cross_products", nullptr}; // older scene files' name
constexpr int k_analytic_method = 3;                                        // HEIGHTFIELD_ANALYTIC
const char *const k_stages[] = {"vertex", "fragment", nullptr};
// The `heightmap` names that are not files. analytic: heightfield_analytic (shaders/atoll/
// heightfield.glsl) sampled and quantised here, the field whose exact normals (normal_method
// analytic) are the error reference of a sweep.
const char *const k_island = "island";
const char *const k_analytic = "analytic";

// Where a `heightmap` value is read from. Any other name is a file relative to the scene's
// folder, read by the host's image service, whose "scene:" rules refuse absolute paths, '..'
// and links out of that folder (see ATOLL_SUITE_IMAGES): the name can only ever reach an
// image beside the scene, never a library or anything outside.
std::string heightmap_path(const std::string &name) {
    if (name.empty() || name == k_island) return "assets/island.png";
    return "scene:" + name;
}

struct Config {
    std::string heightmap;
    Encoding encoding;
    uint32_t channel;
    double nodata;
    int mesh_resolution, shadow_caster_step;
    double world_size, height_scale;
    int normal_method, normal_stage;
    uint32_t analytic_size;
    int analytic_bits;
    bool rebake_every_frame;
    double sand_level, blend;
    std::array<float, 3> sun_direction, sun_color, ambient_color;
    int tess_patches;
    double lod_morph;
    bool flat_patches;
    bool wireframe;
};

std::vector<atl::Setting<Config>> settings() {
    static const double resolutions[] = {65, 129, 257, 513}; // the reference, 1025, is measured anyway
    static const double caster_steps[] = {2, 4};             // the reference, 1, is measured anyway
    // analytic is left out of the methods swept: it exists only for heightmap analytic.
    static const double methods[] = {0, 1, 2};
    static const double stages[] = {0, 1};
    namespace lit = atl::lighting;
    return {
        atl::setting(
            &Config::heightmap,
            atl::string_param(
                "heightmap", k_island,
                "island (or empty): the generated island; analytic: the test field; else an image file relative to the "
                "scene's folder (any format, found by content; ./island for a file named island).")),
        atl::setting(
            &Config::encoding,
            atl::enum_param("encoding", k_encodings, 0,
                            "greyscale: one channel; terrain_rgb: h = (R*65536 + G*256 + B)*0.1 - 10000 metres.")),
        atl::setting(&Config::channel,
                     atl::int_param("channel", 0, 0, 3, "Channel holding heights (greyscale encoding).")),
        atl::setting(&Config::nodata, atl::float_param("nodata", -32768.0, -1e30, 1e30,
                                                       "Height value marking voids; filled, never used.")),
        atl::setting(&Config::mesh_resolution,
                     atl::quality_knob(
                         atl::int_param("mesh_resolution", 257, 2, 2049,
                                        "Grid vertices per side (one per texel when equal to the heightmap's size)."),
                         1025, resolutions)),
        atl::setting(
            &Config::shadow_caster_step,
            atl::quality_knob(
                atl::int_param(
                    "shadow_caster_step", 1, 1, 64,
                    "Grid step of the terrain as shadow maps see it: 1 every vertex, 2 every other one (a quarter of "
                    "the triangles), 4 every fourth. The grid only: the tessellated variant casts as it is drawn."),
                1, caster_steps)),
        atl::setting(&Config::world_size,
                     atl::float_param("world_size", 64.0, 0.0, 1e6, "Width and depth of the terrain, world units.")),
        atl::setting(&Config::height_scale,
                     atl::float_param("height_scale", 8.0, 0.0, 1e6, "World height of the top of the height range.")),
        atl::setting(
            &Config::normal_method,
            atl::quality_knob(
                atl::enum_param(
                    "normal_method", k_methods, 1,
                    "cross_products: the mean of four cross products towards the neighbours, clamp-to-edge (the "
                    "reference scene's); central: central differences, one-sided at borders; central_clamp: "
                    "clamp-to-edge borders; analytic: exact (heightmap analytic only; the error reference).",
                    k_method_aliases),
                1, methods)),
        atl::setting(&Config::normal_stage,
                     atl::quality_knob(atl::enum_param("normal_stage", k_stages, 0,
                                                       "vertex: normals baked per texel, interpolated between grid "
                                                       "vertices; fragment: computed per fragment from the heights."),
                                       1, stages)),
        atl::setting(&Config::analytic_size,
                     atl::int_param("analytic_size", 513, 1, 8192, "Texels per side of heightmap analytic.")),
        atl::setting(
            &Config::analytic_bits,
            atl::int_param(
                "analytic_bits", 16, 0, 16,
                "Quantisation of heightmap analytic, like an integer image of that many bits; 0 keeps 32-bit floats.")),
        atl::setting(&Config::rebake_every_frame,
                     atl::bool_param("rebake_every_frame", false,
                                     "Bake the vertex-stage normals every frame, not once per change, so a sweep's GPU "
                                     "time includes their cost (measurement only).")),
        atl::setting(&Config::sand_level,
                     atl::float_param("sand_level", 0.12, 0.0, 1.0, "Height fraction where sand turns to grass.")),
        atl::setting(&Config::blend,
                     atl::float_param("blend", 0.04, 0.0, 0.5, "Half-width of the sand-to-grass transition.")),
        atl::setting(&Config::sun_direction,
                     atl::vec3_param("sun_direction", ATOLL_PARAM_DIRECTION, lit::k_default_sun_direction, 0, 0,
                                     "Towards the default sun (used when no lighting plugin is loaded).",
                                     ATOLL_PARAM_NO_RANGE)),
        atl::setting(&Config::sun_color,
                     atl::vec3_param("sun_color", ATOLL_PARAM_COLOR, lit::k_default_sun_color, 0, 64, "Sun colour.")),
        atl::setting(&Config::ambient_color, atl::vec3_param("ambient_color", ATOLL_PARAM_COLOR, lit::k_default_ambient,
                                                             0, 64, "Sky fill light.")),
        atl::setting(&Config::tess_patches,
                     atl::int_param("tess_patches", 32, 1, 1024,
                                    "Patches per side of the tessellated variant (drawn instead of the grid while a "
                                    "tessellation plugin offers its policy).")),
        atl::setting(&Config::lod_morph,
                     atl::float_param("lod_morph", 0.3, 0.0, 1.0,
                                      "Geomorphing of the tessellated variant under the policy's integer partition: "
                                      "levels are powers of two and vertices morph towards the next coarser level over "
                                      "this last part of each level's range (0: no morph, the levels pop).")),
        atl::setting(
            &Config::flat_patches,
            atl::bool_param("flat_patches", true,
                            "Draw a patch of the tessellated variant whose heights are all equal (a sea floor, "
                            "a plateau, filled voids) as one quad: the same image from fewer triangles.")),
        atl::setting(&Config::wireframe,
                     atl::bool_param("wireframe", false, "Draw the triangles' edges (either variant).")),
    };
}

class Terrain final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.terrain",
                "Terrain",
                1,
                0,
                0,
                "Heightmap terrain: displaced grid, height-field normals, sand/grass/rock shading.",
                {},
                {"terrain"}};
    }

    explicit Terrain(atl::Host &host) : Plugin(host), settings_(host, settings()) {
        atl::load_gl(host);
        depth_program_ = host.build_program(
            {{ATOLL_STAGE_VERTEX, "shaders/terrain.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/depth.frag"}});
        normal_program_ = host.build_program({{ATOLL_STAGE_COMPUTE, "shaders/normals.comp"}});
        glCreateVertexArrays(1, &vao_);
        // World-space normals in plan view, for the angular-error sweep (plugins/terrain/sweep):
        // its own 32-bit float target (scene.color's half floats would hide errors below ~0.05
        // degrees), written only when a scene outputs it, culled otherwise.
        host.add_resource("terrain.normals", ATOLL_FORMAT_RGBA32F);
        host.add_pass({"terrain.normals", {}, {"terrain.normals"}}, [this](const atl::PassContext &ctx) {
            GLuint &program = normals_out_programs_[fragment_stage()];
            if (!program) program = build_lit("#define TERRAIN_NORMALS_OUTPUT 1\n");
            draw(ctx.camera(), program, Mode::normals);
        });
        // Reads and writes the scene targets: it draws over what the sky (or any creator) left.
        // Lit (deferred, see draw_lit) by the lighting plugin's list and shadow maps when a scene
        // has them, else by the default sun; each shader variant is compiled when first needed.
        // The tessellation policy (atoll/tessellation.hpp) is read by a pass of its own, kept
        // live by terrain.draw's read of "terrain.tessellation" (an ordering token, never
        // written), so that the shadow pass's depth drawing of this frame already knows it when
        // it runs after this pass (a scene lists the tessellation plugin before the lighting
        // plugin for that).
        host.add_resource(atl::ResourceSpec{"terrain.tessellation", ATOLL_FORMAT_BUFFER, 0.0f, 16, 0, 0, 0, {}});
        atl::PassSpec policy{"terrain.tessellation", {}, {"terrain.tessellation"}, ATOLL_PASS_NO_FRAMEBUFFER};
        policy.optional_reads = atl::tessellation::k_optional_reads;
        host.add_pass(policy, [this](const atl::PassContext &ctx) { policy_.read(ctx); });
        atl::PassSpec spec{"terrain.draw",
                           {"scene.color", "scene.depth", "terrain.tessellation"},
                           {"scene.color", "scene.depth"},
                           ATOLL_PASS_GEOMETRY};
        spec.optional_reads = atl::lighting::k_optional_reads;
        host.add_pass(spec, [this](const atl::PassContext &ctx) { draw_lit(ctx); });
        // Depth only for now: the colour phase joins when the shared lit pass exists, so the
        // terrain is not drawn twice by terrain.draw and by that pass.
        // Two drawables, one drawing at a time: the grid, cached in shadow maps while nothing
        // changes, and the tessellated variant, whose factors follow the main camera, so a
        // shadow map re-renders whenever that camera moves (FOLLOWS_VIEW) and sees the surface
        // the camera sees (the policy's camera drives the factors in every phase).
        host.add_drawable(
            "terrain.mesh", ATOLL_PHASE_DEPTH,
            [this](const atoll_draw_context &dc) {
                if (!policy_.present()) draw(*dc.camera, depth_program_, Mode::depth);
            },
            {}, {}, 0,
            [this](const atoll_draw_context &, std::array<float, 3> &mn, std::array<float, 3> &mx) {
                return bounds(mn, mx) && !policy_.present();
            });
        host.add_drawable(
            "terrain.tessellated", ATOLL_PHASE_DEPTH,
            [this](const atoll_draw_context &dc) {
                if (!policy_.present()) return;
                GLuint &program = tess_depth_[tess_variant()];
                if (!program) program = build_tessellated("shaders/depth.frag", "");
                draw(*dc.camera, program, Mode::depth, true);
            },
            {}, {}, ATOLL_DRAWABLE_FOLLOWS_VIEW,
            [this](const atoll_draw_context &, std::array<float, 3> &mn, std::array<float, 3> &mx) {
                return bounds(mn, mx) && policy_.present();
            });
    }

    ~Terrain() override {
        glDeleteVertexArrays(1, &vao_);
        glDeleteBuffers(1, &indices_);
        glDeleteVertexArrays(1, &caster_vao_);
        glDeleteBuffers(1, &caster_indices_);
        glDeleteTextures(1, &heights_tex_);
        glDeleteTextures(1, &normals_tex_);
        glDeleteTextures(1, &patch_bounds_tex_);
        glDeleteProgram(depth_program_);
        glDeleteProgram(normal_program_);
        for (GLuint p : normals_out_programs_) glDeleteProgram(p);
        for (GLuint p : tess_depth_) glDeleteProgram(p);
        for (GLuint p : surface_) glDeleteProgram(p);
        for (const auto &by_partition : tess_surface_)
            for (GLuint p : by_partition) glDeleteProgram(p);
        glDeleteFramebuffers(1, &surface_fbo_);
        glDeleteTextures(2, surface_tex_);
    }

private:
    enum class Mode { depth, lit, normals };

    // The colour phase, deferred: the surface pass writes position, height and normal into the
    // plugin's own targets (depth-testing against scene.depth as before), then one full-screen
    // pass shades each pixel the terrain covers, once. Forward shading ran the four lights and
    // two shadow lookups for every lane of llvmpipe's 4x2 pixel blocks a triangle touched, and
    // the level of detail's 6-pixel triangles touch several times the pixels they cover.
    void draw_lit(const atl::PassContext &ctx) {
        const bool tess = policy_.present();
        GLuint &surface = tess ? tess_surface_[fragment_stage()][tess_variant()] : surface_[fragment_stage()];
        if (!surface) surface = tess ? build_tessellated("shaders/terrain.frag", lit_defines()) : build_lit("");
        bind_surface_targets(ctx);
        draw(ctx.camera(), surface, Mode::lit, tess);
        glBindFramebuffer(GL_FRAMEBUFFER, ctx.framebuffer());

        const auto f = atl::lighting::features(ctx);
        const GLuint program = resolve_.get(f, [&](const std::string &defines) {
            return host().build_program(
                {{ATOLL_STAGE_VERTEX, "shaders/resolve.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/resolve.frag"}},
                defines);
        });
        set_shading(program, ctx.camera());
        bindings_.bind(ctx, f);
        glBindTextureUnit(2, surface_tex_[0]);
        glBindTextureUnit(3, surface_tex_[1]);
        glUseProgram(program);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_GREATER); // the triangle lies at depth 1: only where a surface drew
        glDepthMask(GL_FALSE);
        // The shading triangle covers the screen whatever the polygon mode (the wireframe view
        // draws this pass in lines): only where the surface drew is it shaded.
        GLint found_mode[2] = {GL_FILL, GL_FILL};
        glGetIntegerv(GL_POLYGON_MODE, found_mode);
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        glBindVertexArray(vao_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glBindVertexArray(0);
        glPolygonMode(GL_FRONT_AND_BACK, static_cast<GLenum>(found_mode[0]));
        glDepthMask(GL_TRUE);
        glDepthFunc(GL_LESS);
        glDisable(GL_DEPTH_TEST);
        glBindTextureUnit(2, 0);
        glBindTextureUnit(3, 0);
        glUseProgram(0);
        bindings_.unbind();
    }

    // The surface pass's targets, sized like scene.color, sharing scene.depth. Only the normal
    // target is cleared (normal.w 0: not terrain): the position is read only where it is 1.
    void bind_surface_targets(const atl::PassContext &ctx) {
        const auto w = GLsizei(ctx.width()), h = GLsizei(ctx.height());
        const GLuint depth = ctx.texture("scene.depth");
        if (!surface_fbo_ || w != surface_w_ || h != surface_h_ || depth != surface_depth_) {
            glDeleteFramebuffers(1, &surface_fbo_);
            glDeleteTextures(2, surface_tex_);
            glCreateTextures(GL_TEXTURE_2D, 2, surface_tex_);
            glTextureStorage2D(surface_tex_[0], 1, GL_RGBA32F, w, h); // world position, height fraction
            glTextureStorage2D(surface_tex_[1], 1, GL_RGBA16F, w, h); // unit normal, coverage
            glCreateFramebuffers(1, &surface_fbo_);
            glNamedFramebufferTexture(surface_fbo_, GL_COLOR_ATTACHMENT0, surface_tex_[0], 0);
            glNamedFramebufferTexture(surface_fbo_, GL_COLOR_ATTACHMENT1, surface_tex_[1], 0);
            glNamedFramebufferTexture(surface_fbo_, GL_DEPTH_ATTACHMENT, depth, 0);
            const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
            glNamedFramebufferDrawBuffers(surface_fbo_, 2, buffers);
            const GLenum status = glCheckNamedFramebufferStatus(surface_fbo_, GL_FRAMEBUFFER);
            if (status != GL_FRAMEBUFFER_COMPLETE)
                throw atl::Error("terrain.draw: its surface targets (" + std::to_string(w) + "x" + std::to_string(h) +
                                 ") and scene.depth do not form a complete framebuffer (GL status " +
                                 std::to_string(status) + "); scene.depth must be the size of scene.color");
            surface_w_ = w, surface_h_ = h, surface_depth_ = depth;
        }
        glBindFramebuffer(GL_FRAMEBUFFER, surface_fbo_);
        const GLfloat zero[4] = {0, 0, 0, 0};
        glClearNamedFramebufferfv(surface_fbo_, GL_COLOR, 1, zero); // draw buffer 1: the normal
    }

    // The lit shading's uniforms: the eye and the default sun's, used when no lighting plugin is.
    void set_shading(GLuint program, const atoll_camera &cam) {
        const Config &c = settings_.get();
        auto loc = [&](const char *name) { return glGetUniformLocation(program, name); };
        glProgramUniform3f(program, loc("u_eye"), cam.position[0], cam.position[1], cam.position[2]);
        auto set3 = [&](const char *name, const std::array<float, 3> &v) {
            glProgramUniform3f(program, loc(name), v[0], v[1], v[2]);
        };
        set3("u_to_light", c.sun_direction);
        set3("u_light_color", c.sun_color);
        set3("u_ambient", c.ambient_color);
        glProgramUniform1f(program, loc("u_sand_level"), float(c.sand_level));
        glProgramUniform1f(program, loc("u_blend"), float(c.blend));
    }

    // Brings GPU state up to date with the parameters; each stage only when its inputs changed.
    void update() {
        const uint64_t generation = settings_.generation();
        if (generation == generation_) return;
        const Config &c = settings_.get();
        const bool analytic = c.heightmap == k_analytic;
        if (c.normal_method == k_analytic_method && !analytic)
            throw atl::Error(
                "normal_method analytic is exact only for heightmap analytic (the test field it "
                "differentiates), but heightmap is '" +
                c.heightmap +
                "'; set normal_method to cross_products, central or central_clamp, or heightmap to analytic");
        // Only the parameters the heights come from: those of the other source stay out.
        const Source source = analytic ? Source{k_analytic, {}, 0, 0.0, c.analytic_size, c.analytic_bits}
                                       : Source{heightmap_path(c.heightmap), c.encoding, c.channel, c.nodata, 0, 0};
        if (source != loaded_) {
            loaded_.reset(); // stays empty if loading throws, so the next frame retries
            if (analytic) load_analytic(c.analytic_size, c.analytic_bits);
            else load(heightmap_path(c.heightmap), c.encoding, c.channel, c.nodata);
            loaded_ = source;
            baked_.reset();
        }
        const float world = float(c.world_size), scale = float(c.height_scale);
        if (const Bake inputs{world, scale, c.normal_method}; inputs != baked_) {
            bake(world, scale, c.normal_method);
            baked_ = inputs;
        }
        if (c.mesh_resolution != grid_) build_grid(c.mesh_resolution);
        generation_ = generation; // only once everything succeeded: a failure retries next frame
    }

    void load(const std::string &path, Encoding encoding, uint32_t channel, double nodata) {
        const atl::Image image = host().load_image(path);
        const auto &raw = image.raw();
        // Past the limit glTextureStorage2D fails and the terrain would draw from no texture.
        GLint max_size = 0;
        glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
        if (image.width() > uint32_t(max_size) || image.height() > uint32_t(max_size))
            throw atl::Error("heightmap '" + path + "': " + std::to_string(image.width()) + "x" +
                             std::to_string(image.height()) + " texels is over this GL's GL_MAX_TEXTURE_SIZE of " +
                             std::to_string(max_size) + "; resample it to at most " + std::to_string(max_size) +
                             " texels a side");
        const auto heights =
            atl::terrain::decode(image.pixels(), image.width(), image.height(), image.channels(), raw.is_float != 0,
                                 encoding, channel, nodata, "heightmap '" + path + "'");
        std::ostringstream msg;
        msg << "heightmap '" << path << "': " << raw.width << "x" << raw.height << " " << raw.format << ", "
            << raw.bits_per_channel << "-bit" << (raw.is_float ? " float" : "") << "; heights " << heights.low << " to "
            << heights.high << (raw.is_float || encoding == Encoding::terrain_rgb ? " m" : " (fraction)")
            << " mapped to 0..height_scale";
        if (heights.voids) msg << "; " << heights.voids << " void texel(s) filled with the lowest height";
        host().info(msg.str());
        upload(heights);
    }

    // heightfield_analytic at texel centres u = x / (size - 1), rounded like an integer image of
    // `bits` bits (0: left as floats), so 8- and 16-bit errors are measured on the same field.
    void load_analytic(uint32_t size, int bits) {
        atl::terrain::Heights heights;
        heights.width = heights.height = size;
        heights.values.resize(size_t(size) * size);
        const double levels = bits > 0 ? double((1u << bits) - 1u) : 0.0;
        const float step = size > 1 ? 1.0f / float(size - 1) : 0.0f;
        for (uint32_t z = 0; z < size; ++z)
            for (uint32_t x = 0; x < size; ++x) {
                double v = atl::glsl::heightfield_analytic(glm::vec2(float(x) * step, float(z) * step));
                if (levels > 0) v = std::round(v * levels) / levels;
                heights.values[size_t(z) * size + x] = float(v);
            }
        upload(heights, false); // the normals are the field's own, not its heights'
    }

    void upload(const atl::terrain::Heights &heights, bool normals_from_heights = true) {
        tiles_ = atl::terrain::tile_bounds(heights);
        flat_allowed_ = normals_from_heights;
        bounds_patches_ = 0;
        glDeleteTextures(1, &heights_tex_);
        glDeleteTextures(1, &normals_tex_);
        width_ = heights.width;
        height_ = heights.height;
        glCreateTextures(GL_TEXTURE_2D, 1, &heights_tex_);
        glTextureStorage2D(heights_tex_, 1, GL_R32F, GLsizei(width_), GLsizei(height_));
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTextureSubImage2D(heights_tex_, 0, 0, 0, GLsizei(width_), GLsizei(height_), GL_RED, GL_FLOAT,
                            heights.values.data());
        glCreateTextures(GL_TEXTURE_2D, 1, &normals_tex_);
        glTextureStorage2D(normals_tex_, 1, GL_RGBA32F, GLsizei(width_), GLsizei(height_));
        for (GLuint t : {heights_tex_, normals_tex_}) {
            glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
            glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
            glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        }
    }

    void bake(float world, float scale, int method) {
        const float dx = width_ > 1 ? world / float(width_ - 1) : 0.0f;
        const float dz = height_ > 1 ? world / float(height_ - 1) : 0.0f;
        glUseProgram(normal_program_);
        glProgramUniform1f(normal_program_, glGetUniformLocation(normal_program_, "u_height_scale"), scale);
        glProgramUniform2f(normal_program_, glGetUniformLocation(normal_program_, "u_spacing"), dx, dz);
        glProgramUniform1i(normal_program_, glGetUniformLocation(normal_program_, "u_method"), method);
        glProgramUniform1f(normal_program_, glGetUniformLocation(normal_program_, "u_world_size"), world);
        glBindTextureUnit(0, heights_tex_);
        glBindImageTexture(0, normals_tex_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
        glDispatchCompute((width_ + 7) / 8, (height_ + 7) / 8, 1);
        glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
        glBindImageTexture(0, 0, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
        glUseProgram(0);
    }

    // Per patch of the tessellated variant, the range of height fractions it can show
    // (atl::terrain::patch_range): its culling box, and whether it is flat.
    void build_patch_bounds(int patches) {
        std::vector<float> texels(size_t(patches) * size_t(patches) * 2);
        for (int z = 0; z < patches; ++z)
            for (int x = 0; x < patches; ++x) {
                const auto r = atl::terrain::patch_range(tiles_, patches, x, z);
                texels[(size_t(z) * size_t(patches) + size_t(x)) * 2] = r.lo;
                texels[(size_t(z) * size_t(patches) + size_t(x)) * 2 + 1] = r.hi;
            }
        glDeleteTextures(1, &patch_bounds_tex_);
        glCreateTextures(GL_TEXTURE_2D, 1, &patch_bounds_tex_);
        glTextureStorage2D(patch_bounds_tex_, 1, GL_RG32F, patches, patches);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTextureSubImage2D(patch_bounds_tex_, 0, 0, 0, patches, patches, GL_RG, GL_FLOAT, texels.data());
        bounds_patches_ = patches;
    }

    // The triangles of a grid x grid vertex grid into `buffer` (replaced), bound to `vao`.
    static GLsizei build_grid_indices(int grid, GLuint vao, GLuint &buffer) {
        std::vector<uint32_t> idx;
        idx.reserve(size_t(grid - 1) * size_t(grid - 1) * 6);
        for (int j = 0; j + 1 < grid; ++j)
            for (int i = 0; i + 1 < grid; ++i) {
                const uint32_t a = uint32_t(j * grid + i), b = a + 1, c = a + uint32_t(grid), e = c + 1;
                // Counter-clockwise seen from above (+y), with +z towards the viewer.
                idx.insert(idx.end(), {a, c, b, b, c, e});
            }
        glDeleteBuffers(1, &buffer);
        glCreateBuffers(1, &buffer);
        glNamedBufferStorage(buffer, GLsizeiptr(idx.size() * sizeof(uint32_t)), idx.data(), 0);
        glVertexArrayElementBuffer(vao, buffer);
        return GLsizei(idx.size());
    }

    void build_grid(int grid) {
        index_count_ = build_grid_indices(grid, vao_, indices_);
        grid_ = grid;
    }

    // The grid shadow maps draw: every step-th vertex of the mesh grid (its corners kept, so the
    // caster covers the same square), from the same heights texture.
    int caster_grid() const { return std::max(2, (grid_ - 1) / settings_.get().shadow_caster_step + 1); }

    bool fragment_stage() const { return settings_.get().normal_stage == 1; }
    uint32_t partition() const { return std::min<uint32_t>(policy_.data().header.z, 2u); }
    // The policy's partition mode, or 3: the integer one geomorphed (shaders/morph.glsl). The
    // fractional modes already move vertices continuously as factors change.
    bool morphing() const { return partition() == atl::tessellation::k_integer && settings_.get().lod_morph > 0.0; }
    uint32_t tess_variant() const { return morphing() ? 3u : partition(); }

    // Heights are normalised to [0, 1] and scaled by height_scale, so the box is exact in x and
    // z and conservative in y (for shadow volumes fitted to the casters).
    bool bounds(std::array<float, 3> &mn, std::array<float, 3> &mx) const {
        const Config &c = settings_.get();
        const float w = 0.5f * float(c.world_size);
        const float top = float(c.height_scale);
        mn = {-w, 0.0f, -w}, mx = {w, top, w};
        return w > 0.0f;
    }
    std::string lit_defines() const { return fragment_stage() ? "#define TERRAIN_FRAGMENT_NORMALS 1\n" : ""; }
    // The tessellated variant: built only once a policy exists, so a scene without a
    // tessellation plugin compiles no tessellation shader.
    GLuint build_tessellated(const char *fragment, const std::string &defines) {
        return host().build_program({{ATOLL_STAGE_VERTEX, "shaders/patches.vert"},
                                     {ATOLL_STAGE_TESS_CONTROL, "shaders/patches.tesc"},
                                     {ATOLL_STAGE_TESS_EVALUATION, "shaders/patches.tese"},
                                     {ATOLL_STAGE_FRAGMENT, fragment}},
                                    atl::tessellation::defines(policy_.data()) +
                                        (morphing() ? "#define TERRAIN_MORPH 1\n" : "") + defines);
    }
    // The lit (or normals-output) program with `defines`, in this frame's normal stage.
    GLuint build_lit(const std::string &defines) {
        return host().build_program(
            {{ATOLL_STAGE_VERTEX, "shaders/terrain.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/terrain.frag"}},
            lit_defines() + defines);
    }

    void draw(const atoll_camera &cam, GLuint program, Mode mode, bool tessellated = false) {
        update();
        const Config &c = settings_.get();
        // The depth phase needs no normals; only a draw that reads the baked ones re-bakes.
        if (mode != Mode::depth && !fragment_stage() && c.rebake_every_frame)
            bake(float(c.world_size), float(c.height_scale), c.normal_method);
        const glm::mat4 vp = glm::make_mat4(cam.projection) * glm::make_mat4(cam.view);
        auto loc = [&](const char *name) { return glGetUniformLocation(program, name); };
        glProgramUniformMatrix4fv(program, loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
        // The grid drawn: the mesh, or in shadow maps (the depth phase) its coarser caster.
        int grid = grid_;
        GLuint vao = vao_;
        GLsizei count = index_count_;
        if (const int caster = caster_grid(); mode == Mode::depth && !tessellated && caster != grid_) {
            grid = caster;
            if (grid != caster_grid_) {
                if (!caster_vao_) glCreateVertexArrays(1, &caster_vao_);
                caster_count_ = build_grid_indices(grid, caster_vao_, caster_indices_);
                caster_grid_ = grid;
            }
            vao = caster_vao_;
            count = caster_count_;
        }
        glProgramUniform1i(program, loc("u_grid"), grid);
        glProgramUniform1f(program, loc("u_world_size"), float(c.world_size));
        glProgramUniform1f(program, loc("u_height_scale"), float(c.height_scale));
        glProgramUniform1i(program, loc("u_plan"), mode == Mode::normals);
        glProgramUniform1i(program, loc("u_method"), c.normal_method);
        const int patches = c.tess_patches;
        if (tessellated) {
            if (patches != bounds_patches_) build_patch_bounds(patches); // only a tessellated scene pays
            glProgramUniform1i(program, loc("u_patches"), patches);
            glProgramUniform1f(program, loc("u_morph_region"), float(c.lod_morph));
            glProgramUniform1i(program, loc("u_flat_patches"), c.flat_patches && flat_allowed_);
            glBindTextureUnit(2, patch_bounds_tex_);
        }
        glUseProgram(program);
        glBindTextureUnit(0, heights_tex_);
        glBindTextureUnit(1, normals_tex_);
        // Plan view has no depth target and no overlap (a height field is single-valued).
        if (mode == Mode::normals) glDisable(GL_DEPTH_TEST);
        else glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glDisable(GL_CULL_FACE); // seen from below at grazing angles the skirt-less edge stays closed
        glBindVertexArray(vao);
        const bool wire = mode == Mode::lit && c.wireframe;
        // The polygon mode is left as found: the viewer's wireframe sets it for the whole frame.
        GLint found_mode[2] = {GL_FILL, GL_FILL};
        glGetIntegerv(GL_POLYGON_MODE, found_mode);
        if (wire) glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
        if (tessellated) {
            policy_.bind();
            atl::tessellation::draw_patches(policy_.data(), uint32_t(patches * patches));
            atl::tessellation::Policy::unbind();
        } else {
            glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
        }
        if (wire) glPolygonMode(GL_FRONT_AND_BACK, static_cast<GLenum>(found_mode[0]));
        glBindVertexArray(0);
        glUseProgram(0);
    }

    // What the heights texture and the baked normals were made from: each is redone only when
    // its own inputs change, not on every change of the parameters.
    using Source = std::tuple<std::string, Encoding, uint32_t, double, uint32_t, int>;
    using Bake = std::tuple<float, float, int>;
    mutable atl::Settings<Config> settings_; // read by the const queries the drawables ask
    GLuint depth_program_ = 0, normal_program_ = 0, vao_ = 0, indices_ = 0;
    GLuint normals_out_programs_[2] = {}; // by fragment_stage()
    GLuint heights_tex_ = 0, normals_tex_ = 0;
    uint32_t width_ = 0, height_ = 0;
    atl::terrain::TileBounds tiles_; // of the heights loaded
    bool flat_allowed_ = true;       // the normals come from the heights (not the analytic field)
    GLuint patch_bounds_tex_ = 0;    // build_patch_bounds for bounds_patches_ (0: none yet)
    int bounds_patches_ = 0;
    int grid_ = 0;
    GLsizei index_count_ = 0;
    GLuint caster_vao_ = 0, caster_indices_ = 0; // the shadow maps' grid (shadow_caster_step > 1)
    int caster_grid_ = 0;
    GLsizei caster_count_ = 0;
    uint64_t generation_ = 0; // settings_'s generation the GPU state was last brought up to
    std::optional<Source> loaded_;
    std::optional<Bake> baked_;
    GLuint surface_[2] = {};          // by fragment_stage()
    GLuint tess_surface_[2][4] = {};  // by fragment_stage() and tess_variant() (a layout qualifier, the morph)
    atl::lighting::Variants resolve_; // by the lighting's configuration
    GLuint surface_fbo_ = 0, surface_tex_[2] = {}, surface_depth_ = 0;
    GLsizei surface_w_ = 0, surface_h_ = 0;
    GLuint tess_depth_[4] = {}; // by tess_variant()
    atl::tessellation::Policy policy_;
    atl::lighting::Bindings bindings_;
};

} // namespace

ATOLL_PLUGIN(Terrain)
