// Water: a grid over the scene displaced by a sum of Gerstner waves or by the reference scene's blend of two
// heightmaps, drawn as a blended surface after the opaque geometry. It reads the opaque depth to
// depth-test itself and to fade towards the shore, and is lit (specular from every light,
// shadows received) through the installed lighting contract, or by a default sun without it.
#include "water_math.hpp"

#include "atoll/depth_tested.hpp"
#include "atoll/environment.hpp"
#include "atoll/gl.hpp"
#include "atoll/lighting.hpp"
#include "atoll/settings.hpp"

#include <glad/gl.h>

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

const char *const k_models[] = {"gerstner", "blend", nullptr};
const char *const k_normal_methods[] = {"analytic", "finite_differences", nullptr};
const char *const k_stages[] = {"fragment", "vertex", nullptr}; // shadow_stage, light_stage
enum Model { k_gerstner = 0, k_blend = 1 };
constexpr int k_tiles = 16;                // tiles per side: the unit of culling
constexpr int k_cosines = 8;               // per heightmap of the blend model
constexpr double k_steepness_limit = 1.0;  // sum of Q k A at which crests fold into cusps
constexpr GLuint k_wave_binding = 4;       // water.vert's WaterWaves (the lighting contract owns 3)
constexpr size_t k_max_uniform_waves = 32; // up to this many, the set is compiled in (water.vert)

class Water final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.water",
                "Water",
                1,
                0,
                0,
                "Animated water (Gerstner waves or the reference scene's heightmap blend), blended over the opaque "
                "scene with Fresnel, depth tint, shore fade, lit and shadowed.",
                {},
                {"water"}};
    }

    explicit Water(atl::Host &host) : Plugin(host), params_(host, declared()) {
        atl::load_gl(host);
        glCreateVertexArrays(1, &vao_);
        glCreateBuffers(1, &waves_buffer_);
        glCreateSamplers(1, &depth_sampler_);
        glSamplerParameteri(depth_sampler_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glSamplerParameteri(depth_sampler_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glSamplerParameteri(depth_sampler_, GL_TEXTURE_COMPARE_MODE, GL_NONE);

        // Blended over the opaque scene: it reads the opaque depth without writing it, so the frame
        // graph runs it after every pass that writes scene.depth, and it modifies the colour.
        atl::PassSpec spec{"water.draw", {"scene.color", "scene.depth"}, {"scene.color"}, ATOLL_PASS_GEOMETRY};
        spec.optional_reads = atl::lighting::k_optional_reads;
        for (const auto &r : atl::environment::k_optional_reads) spec.optional_reads.push_back(r);
        host.add_pass(spec, [this](const atl::PassContext &ctx) { draw_lit(ctx); });
        host.add_drawable(
            "water.surface", ATOLL_PHASE_DEPTH, [this](const atoll_draw_context &dc) { draw_depth(dc); }, {}, {},
            ATOLL_DRAWABLE_ANIMATED, [this](const atoll_draw_context &, auto &mn, auto &mx) { return bounds(mn, mx); });
    }

    ~Water() override {
        glDeleteVertexArrays(1, &vao_);
        glDeleteBuffers(1, &waves_buffer_);
        for (const auto &[_, b] : indices_) glDeleteBuffers(1, &b);
        glDeleteSamplers(1, &depth_sampler_);
        for (const auto &[_, p] : depth_programs_) glDeleteProgram(p);
    }

private:
    struct Params {
        int model, normal_method;
        float level, size;
        int resolution;
        float lod_distance;
        int shadow_stage, light_stage;
        bool cull;
        // Gerstner
        int wave_count;
        double wavelength, amplitude, steepness, wind_degrees, spread_degrees, repeat_period;
        uint32_t seed;
        // Blend
        double blend_period, blend_height, heightmap_tile;
        float amplitude_min, amplitude_max, amplitude_cell;
        // Look
        std::array<float, 3> shallow_color, deep_color, sky_zenith, sky_horizon;
        float tint_depth, clarity, shore_fade, fresnel_f0, specular, roughness;
        std::array<float, 3> sun_direction, sun_color, ambient_color;
        bool cast_shadows;
    };

    // In the order the host lists them (scene files, atoll check-plugin, the sweeps).
    static std::vector<atl::Setting<Params>> declared() {
        static const double k_second[] = {1}; // the enum knobs: their second choice against the first
        static const double k_resolutions[] = {64, 128, 256, 512};
        static const double k_lod_distances[] = {64, 32, 16, 8};
        auto stage_knob = [](const char *name, const char *description) {
            return atl::quality_knob(atl::enum_param(name, k_stages, 0, description), 0, k_second);
        };
        return {
            atl::setting(&Params::model,
                         atl::enum_param("model", k_models, k_gerstner,
                                         "gerstner: a sum of Gerstner waves; blend: the reference scene's blend of "
                                         "two heightmaps with a per-vertex random amplitude.")),
            atl::setting(&Params::normal_method,
                         atl::quality_knob(atl::enum_param("normal_method", k_normal_methods, 0,
                                                           "analytic: exact (Gerstner partial derivatives; for blend "
                                                           "the blend of the gradients); finite_differences: the "
                                                           "reference scene's four neighbours at the grid spacing."),
                                           0, k_second)),
            atl::setting(&Params::level,
                         atl::float_param("level", 0.5, -1e6, 1e6, "Rest height of the surface, world units.")),
            atl::setting(&Params::size, atl::float_param("size", 192.0, 1e-3, 1e6,
                                                         "Width and depth of the water grid, centred on the origin.")),
            atl::setting(&Params::resolution,
                         atl::quality_knob(atl::int_param("resolution", 256, k_tiles, 4096,
                                                          "Grid cells per side, a multiple of 16 (the grid is 16x16 "
                                                          "tiles)."),
                                           1024, k_resolutions)),
            atl::setting(&Params::lod_distance,
                         atl::quality_knob(atl::float_param("lod_distance", 32.0, 0.0, 1e6,
                                                            "Distance from the camera (world units) beyond which the "
                                                            "grid spacing grows with the distance (tiles coarsen by "
                                                            "halves; waves shorter than four spacings fade out). 0: "
                                                            "full resolution everywhere."),
                                           0.0, k_lod_distances)),
            atl::setting(&Params::shadow_stage,
                         stage_knob("shadow_stage", "fragment: shadow maps looked up per pixel; vertex: per grid "
                                                    "vertex and interpolated (softer shadow edges, a fraction of the "
                                                    "lookups).")),
            atl::setting(&Params::light_stage,
                         stage_knob("light_stage", "fragment: each light's direction, falloff and spot cone per "
                                                   "pixel; vertex: per grid vertex and interpolated, the highlights "
                                                   "still per pixel (a fraction of the light math; cones and falloff "
                                                   "smoothed over a grid cell).")),
            atl::setting(
                &Params::cull,
                atl::bool_param("cull", true, "Skip the tiles outside the view (off only to measure what it saves).")),
            atl::setting(&Params::wave_count, atl::int_param("wave_count", 4, 0, 10000, "Gerstner waves in the set.")),
            atl::setting(&Params::wavelength, atl::float_param("wavelength", 8.0, 0.01, 1e4,
                                                               "Median wavelength (waves span half to twice it).")),
            atl::setting(&Params::amplitude, atl::float_param("amplitude", 0.15, 0.0, 1e3,
                                                              "Amplitude of a median wave in a set of one; divided "
                                                              "by sqrt(wave_count), proportional to each "
                                                              "wavelength.")),
            atl::setting(&Params::steepness, atl::float_param("steepness", 0.6, 0.0, 8.0,
                                                              "Sum of Q k A over the waves; 1 is the "
                                                              "self-intersection limit, above it a frame is "
                                                              "refused.")),
            atl::setting(&Params::wind_degrees,
                         atl::float_param("wind_degrees", 30.0, -360.0, 360.0,
                                          "Mean direction the waves travel, degrees from +x towards +z.")),
            atl::setting(&Params::spread_degrees,
                         atl::float_param("spread_degrees", 40.0, 0.0, 180.0,
                                          "Directions spread this much either side of the wind.")),
            atl::setting(&Params::repeat_period,
                         atl::float_param("repeat_period", 120.0, 1.0, 1e6,
                                          "Seconds after which the wave set repeats exactly (each wave's frequency "
                                          "is rounded to whole cycles of it).")),
            atl::setting(&Params::seed,
                         atl::int_param("seed", 1, 0, 2147483647,
                                        "Seed of the wave set, the heightmaps and the random amplitudes.")),
            atl::setting(&Params::blend_period,
                         atl::float_param("blend_period", 4.0, 1e-3, 1e6, "Seconds for t to go 0 -> 1 -> 0.")),
            atl::setting(&Params::blend_height,
                         atl::float_param("blend_height", 0.004, 0.0, 100.0,
                                          "Root-mean-square height of each heightmap before the random amplitude, "
                                          "world units.")),
            atl::setting(&Params::heightmap_tile, atl::float_param("heightmap_tile", 24.0, 1e-3, 1e6,
                                                                   "World units over which the heightmaps repeat.")),
            atl::setting(&Params::amplitude_min,
                         atl::float_param("amplitude_min", 1.0, 0.0, 1e3, "Smallest random amplitude factor.")),
            atl::setting(&Params::amplitude_max,
                         atl::float_param("amplitude_max", 30.0, 0.0, 1e3, "Largest random amplitude factor.")),
            atl::setting(&Params::amplitude_cell, atl::float_param("amplitude_cell", 1.0, 1e-3, 1e6,
                                                                   "Spacing of the random amplitudes, world units.")),
            atl::setting(&Params::shallow_color,
                         atl::vec3_param("shallow_color", ATOLL_PARAM_COLOR, {0.10f, 0.50f, 0.50f}, 0, 64,
                                         "Body colour of thin water.")),
            atl::setting(&Params::deep_color, atl::vec3_param("deep_color", ATOLL_PARAM_COLOR, {0.02f, 0.10f, 0.20f}, 0,
                                                              64, "Body colour of deep water.")),
            atl::setting(&Params::sky_zenith, atl::vec3_param("sky_zenith", ATOLL_PARAM_COLOR, {0.10f, 0.30f, 0.78f}, 0,
                                                              64, "Reflected sky overhead.")),
            atl::setting(&Params::sky_horizon, atl::vec3_param("sky_horizon", ATOLL_PARAM_COLOR, {0.75f, 0.85f, 0.95f},
                                                               0, 64, "Reflected sky at the horizon.")),
            atl::setting(&Params::tint_depth,
                         atl::float_param("tint_depth", 1.5, 1e-3, 1e6,
                                          "Water depth (world units) over which shallow turns to deep.")),
            atl::setting(&Params::clarity,
                         atl::float_param("clarity", 0.6, 1e-3, 1e6, "Depth through which the bottom shows at 1/e.")),
            atl::setting(&Params::shore_fade, atl::float_param("shore_fade", 0.3, 1e-3, 1e6,
                                                               "Depth over which the water fades in from the shore.")),
            atl::setting(&Params::fresnel_f0, atl::float_param("fresnel_f0", 0.02, 0.0, 1.0,
                                                               "Reflectance seen straight down (water: 0.02).")),
            atl::setting(&Params::specular,
                         atl::float_param("specular", 1.0, 0.0, 64.0, "Strength of the lights' highlights.")),
            atl::setting(&Params::roughness, atl::float_param("roughness", 0.08, 0.0, 1.0,
                                                              "Perceptual GGX roughness of the highlights and of "
                                                              "the environment's reflection.")),
            atl::setting(&Params::sun_direction,
                         atl::vec3_param("sun_direction", ATOLL_PARAM_DIRECTION, atl::lighting::k_default_sun_direction,
                                         0, 0, "Towards the default sun (used when no lighting plugin is loaded).",
                                         ATOLL_PARAM_NO_RANGE)),
            atl::setting(&Params::sun_color,
                         atl::vec3_param("sun_color", ATOLL_PARAM_COLOR, atl::lighting::k_default_sun_color, 0, 64,
                                         "Default sun colour.")),
            atl::setting(&Params::ambient_color,
                         atl::vec3_param("ambient_color", ATOLL_PARAM_COLOR, atl::lighting::k_default_ambient, 0, 64,
                                         "Default sky fill light.")),
            atl::setting(&Params::cast_shadows,
                         atl::bool_param("cast_shadows", false,
                                         "Draw the water into shadow maps (re-renders them every frame).")),
        };
    }

    // The parameters with what the draw derives from them, re-derived when they change.
    struct Surface : Params {
        std::vector<atl::water::Wave> waves;
        std::vector<glm::vec4> heightmaps;
        float vertical = 0, horizontal = 0; // largest displacement, for the tiles' bounds
    };

    const Surface &surface() {
        const uint64_t generation = params_.generation();
        if (surface_generation_ == generation) return surface_;
        Surface s;
        static_cast<Params &>(s) = params_.get();
        if (s.resolution % k_tiles != 0) {
            const int lo = s.resolution / k_tiles * k_tiles;
            throw atl::Error("water.resolution is " + std::to_string(s.resolution) +
                             ", not a multiple of 16 (the grid is drawn as 16x16 tiles of equal size); set it to " +
                             std::to_string(std::max(lo, k_tiles)) + " or " + std::to_string(lo + k_tiles));
        }
        if (s.model == k_gerstner && s.wave_count > 0 && s.steepness > k_steepness_limit) {
            std::ostringstream m;
            m << "water.steepness is " << s.steepness << ", above the self-intersection limit " << k_steepness_limit
              << " (the sum of Q k A over the waves: above it the crests fold over "
              << "themselves); set water.steepness to at most " << k_steepness_limit;
            throw atl::Error(m.str());
        }
        if (s.model == k_blend && s.amplitude_max < s.amplitude_min) {
            std::ostringstream m;
            m << "water.amplitude_max (" << s.amplitude_max << ") is below water.amplitude_min (" << s.amplitude_min
              << "); the random amplitude lies between them, so raise amplitude_max or lower amplitude_min";
            throw atl::Error(m.str());
        }
        if (s.model == k_gerstner) {
            s.waves = atl::water::gerstner_waves({s.wave_count, s.wavelength, s.amplitude, s.steepness, s.wind_degrees,
                                                  s.spread_degrees, s.repeat_period, s.seed});
            for (const auto &w : s.waves) {
                s.vertical += float(w.amplitude);
                s.horizontal += float(w.q * w.amplitude);
            }
        } else {
            s.heightmaps = atl::water::blend_heightmaps(k_cosines, s.heightmap_tile, s.blend_height, s.seed);
            s.vertical = float(atl::water::heightmaps_peak(s.heightmaps) * std::max(s.amplitude_min, s.amplitude_max));
        }
        surface_ = std::move(s);
        surface_generation_ = generation;
        return surface_;
    }

    bool bounds(std::array<float, 3> &mn, std::array<float, 3> &mx) {
        if (!params_.get().cast_shadows) return false;
        const Surface &s = surface();
        const float w = 0.5f * s.size + s.horizontal;
        mn = {-w, s.level - s.vertical, -w};
        mx = {w, s.level + s.vertical, w};
        return true;
    }

    static size_t wave_terms(const Surface &s) { return s.model == k_gerstner ? s.waves.size() : size_t(k_cosines); }
    static bool uniform_waves(const Surface &s) { return wave_terms(s) <= k_max_uniform_waves; }

    std::string model_defines(const Surface &s) const {
        std::string d = s.model == k_gerstner ? "#define WATER_GERSTNER 1\n" : "";
        if (s.normal_method == 1) d += "#define WATER_FINITE_DIFFERENCES 1\n";
        if (uniform_waves(s))
            d += "#define WATER_WAVE_COUNT " + std::to_string(wave_terms(s)) + "\n#define WATER_WAVE_VEC4S " +
                 std::to_string(std::max<size_t>(1, 2 * wave_terms(s))) + "\n";
        return d;
    }

    // Uploads what the vertex shader reads at `time`: phases are wrapped per wave in double.
    void upload(GLuint program, const Surface &s, double time) {
        if (s.model == k_gerstner) atl::water::pack_gerstner(s.waves, time, s.repeat_period, packed_);
        else packed_ = s.heightmaps;
        if (packed_.empty()) packed_.emplace_back(0.0f); // a zero-sized storage buffer cannot be bound
        auto loc = [&](const char *n) { return glGetUniformLocation(program, n); };
        if (uniform_waves(s)) {
            glProgramUniform4fv(program, loc("water_waves"), GLsizei(packed_.size()), glm::value_ptr(packed_[0]));
        } else {
            glNamedBufferData(waves_buffer_, GLsizeiptr(packed_.size() * sizeof(glm::vec4)), packed_.data(),
                              GL_STREAM_DRAW);
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, k_wave_binding, waves_buffer_);
        }
        glProgramUniform1f(program, loc("u_level"), s.level);
        if (s.model == k_gerstner) {
            glProgramUniform1i(program, loc("u_wave_count"), int(s.waves.size()));
        } else {
            glProgramUniform1i(program, loc("u_wave_count"), k_cosines);
            glProgramUniform1f(program, loc("u_blend_t"), float(atl::water::blend_t(time, s.blend_period)));
            glProgramUniform3f(program, loc("u_amplitude"), s.amplitude_min, s.amplitude_max - s.amplitude_min,
                               1.0f / s.amplitude_cell);
            glProgramUniform1ui(program, loc("u_seed"), s.seed);
        }
    }

    // An index buffer for a tile of c x c cells over (c + 1)^2 vertices numbered row by row.
    GLuint tile_indices(int c) {
        GLuint &b = indices_[c];
        if (b) return b;
        std::vector<uint32_t> idx;
        idx.reserve(size_t(c) * size_t(c) * 6);
        const uint32_t side = uint32_t(c) + 1;
        for (uint32_t j = 0; j < uint32_t(c); ++j)
            for (uint32_t i = 0; i < uint32_t(c); ++i) {
                const uint32_t a = j * side + i, bb = a + 1, d = a + side, e = d + 1;
                idx.insert(idx.end(), {a, d, bb, bb, d, e});
            }
        glCreateBuffers(1, &b);
        glNamedBufferStorage(b, GLsizeiptr(idx.size() * sizeof(uint32_t)), idx.data(), 0);
        return b;
    }

    // A tile's box (grown by the largest displacement) is outside the view when all its corners
    // lie beyond one clip plane.
    static bool outside(const glm::mat4 &vp, glm::vec3 lo, glm::vec3 hi) {
        glm::vec4 c[8];
        for (int k = 0; k < 8; ++k)
            c[k] = vp * glm::vec4(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z, 1.0f);
        for (int axis = 0; axis < 3; ++axis)
            for (float sign : {-1.0f, 1.0f}) {
                bool all = true;
                for (const auto &p : c) all = all && sign * p[axis] > p.w;
                if (all) return true;
            }
        return false;
    }

    // Levels of detail per tile: level L has c / 2^L cells per side, chosen from the distance
    // between the camera and the tile's box, with levels only while the cells halve evenly (so a
    // tile's cells are whole multiples of a finer neighbour's); -1 marks a culled tile.
    void choose_levels(const atoll_camera &cam, const glm::mat4 &vp, const Surface &s, bool cull, float lod_distance) {
        const int c = s.resolution / k_tiles;
        int max_level = 0;
        while ((c >> max_level) % 2 == 0 && (c >> max_level) > 1) ++max_level;
        const float tile = s.size / float(k_tiles), half = 0.5f * s.size;
        const glm::vec3 eye(cam.position[0], cam.position[1], cam.position[2]);
        for (int tz = 0; tz < k_tiles; ++tz)
            for (int tx = 0; tx < k_tiles; ++tx) {
                const float x0 = -half + float(tx) * tile, z0 = -half + float(tz) * tile;
                const glm::vec3 lo(x0 - s.horizontal, s.level - s.vertical, z0 - s.horizontal);
                const glm::vec3 hi(x0 + tile + s.horizontal, s.level + s.vertical, z0 + tile + s.horizontal);
                int &level = levels_[size_t(tz * k_tiles + tx)];
                if (cull && outside(vp, lo, hi)) {
                    level = -1;
                    continue;
                }
                level = 0;
                if (lod_distance > 0) {
                    const float d = glm::length(glm::max(glm::max(lo - eye, eye - hi), glm::vec3(0.0f)));
                    // Spacing at most cell * d / lod_distance (lod_spacing in water_math.glsl)
                    // at the tile's nearest point, so the waves faded for it are not aliased.
                    level = d > lod_distance ? int(std::floor(std::log2(d / lod_distance))) : 0;
                    level = std::min(level, max_level);
                }
            }
    }

    // `view`: the camera's own view, culled and coarsened with distance; a light's view (shadow
    // maps) gets the whole grid at full resolution, as the camera's frustum does not bound it.
    void draw_grid(GLuint program, const atoll_camera &cam, const Surface &s, bool view) {
        const bool cull = view && s.cull;
        const float lod_distance = view ? s.lod_distance : 0.0f;
        const glm::mat4 vp = glm::make_mat4(cam.projection) * glm::make_mat4(cam.view);
        glProgramUniformMatrix4fv(program, glGetUniformLocation(program, "u_view_projection"), 1, GL_FALSE,
                                  glm::value_ptr(vp));
        const int c = s.resolution / k_tiles;
        const float cell = s.size / float(s.resolution);
        glProgramUniform3f(program, glGetUniformLocation(program, "u_grid"), -0.5f * s.size, -0.5f * s.size, cell);
        glProgramUniform4f(program, glGetUniformLocation(program, "u_lod"), cam.position[0], cam.position[1],
                           cam.position[2], lod_distance);
        const GLint tile_loc = glGetUniformLocation(program, "u_tile"),
                    stitch_loc = glGetUniformLocation(program, "u_stitch"),
                    fd_loc = glGetUniformLocation(program, "u_fd_spacing");
        choose_levels(cam, vp, s, cull, lod_distance);
        auto level_at = [&](int tx, int tz) {
            return tx < 0 || tz < 0 || tx >= k_tiles || tz >= k_tiles ? -1 : levels_[size_t(tz * k_tiles + tx)];
        };
        glUseProgram(program);
        glBindVertexArray(vao_);
        drawn_tiles_ = 0;
        drawn_triangles_ = 0;
        for (int tz = 0; tz < k_tiles; ++tz)
            for (int tx = 0; tx < k_tiles; ++tx) {
                const int level = level_at(tx, tz);
                if (level < 0) continue;
                const int cells = c >> level;
                // A coarser neighbour (a culled one draws nothing to meet) sets this edge's step.
                auto stitch = [&](int n) { return n > level ? 1 << (n - level) : 1; };
                glProgramUniform4i(program, stitch_loc, stitch(level_at(tx - 1, tz)), stitch(level_at(tx + 1, tz)),
                                   stitch(level_at(tx, tz - 1)), stitch(level_at(tx, tz + 1)));
                glProgramUniform4i(program, tile_loc, tx * c, tz * c, 1 << level, cells);
                glProgramUniform1f(program, fd_loc, cell * float(1 << level));
                glVertexArrayElementBuffer(vao_, tile_indices(cells));
                glDrawElements(GL_TRIANGLES, GLsizei(cells) * GLsizei(cells) * 6, GL_UNSIGNED_INT, nullptr);
                ++drawn_tiles_;
                drawn_triangles_ += 2 * int64_t(cells) * cells;
            }
        glBindVertexArray(0);
        glUseProgram(0);
    }

    void draw_lit(const atl::PassContext &ctx) {
        const Surface &s = surface();
        auto &h = host();
        const auto f = atl::lighting::features(ctx);
        std::string extra = model_defines(s);
        const bool environment = atl::environment::available(ctx);
        extra += atl::environment::defines(environment);
        // Per-vertex terms need the counts as constants (the varying arrays' sizes): the
        // specialised light configurations have them; the generic one works per fragment.
        if (atl::lighting::specialised(f)) {
            const bool vertex_shadows = s.shadow_stage == 1 && (f.flags & atl::lighting::k_shadows) && f.shadowed > 0;
            if (vertex_shadows) extra += "#define WATER_VERTEX_SHADOWS 1\n";
            if (s.light_stage == 1 && f.lights > 0) {
                if (vertex_light_terms_fit(f.lights, vertex_shadows ? f.shadowed : 0))
                    extra += "#define WATER_VERTEX_LIGHTS 1\n";
            }
        }
        const GLuint program = variants_[extra].get(f, [&](const std::string &defines) {
            return h.build_program(
                {{ATOLL_STAGE_VERTEX, "shaders/water.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/water.frag"}},
                extra + defines);
        });
        upload(program, s, ctx.time());
        const atoll_camera &cam = ctx.camera();
        auto loc = [&](const char *n) { return glGetUniformLocation(program, n); };
        auto vec = [&](const char *n, const std::array<float, 3> &v) {
            glProgramUniform3f(program, loc(n), v[0], v[1], v[2]);
        };
        glProgramUniform3f(program, loc("u_eye"), cam.position[0], cam.position[1], cam.position[2]);
        glProgramUniform2f(program, loc("u_near_far"), cam.near_plane, cam.far_plane);
        vec("u_shallow_color", s.shallow_color);
        vec("u_deep_color", s.deep_color);
        vec("u_sky_zenith", s.sky_zenith);
        vec("u_sky_horizon", s.sky_horizon);
        vec("u_to_sun", s.sun_direction);
        vec("u_sun_color", s.sun_color);
        vec("u_ambient", s.ambient_color);
        glProgramUniform4f(program, loc("u_depths"), s.tint_depth, s.clarity, s.shore_fade, s.fresnel_f0);
        glProgramUniform2f(program, loc("u_specular"), s.specular, s.roughness);
        bindings_.bind(ctx, f);
        if (environment) environment_.bind(ctx);
        // Depth-tested against the opaque scene without writing depth, so the water behind the
        // island is not shaded; the shader reads a copy of the depth for the thickness.
        glBindTextureUnit(0, depth_target_.bind(ctx, GL_LESS));
        glBindSampler(0, depth_sampler_);
        // Premultiplied blending: rgb + (1 - a) * what lies behind.
        glDisable(GL_CULL_FACE); // seen from below when the camera is under water
        glEnable(GL_BLEND);
        glBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
        draw_grid(program, cam, s, true);
        if (drawn_tiles_ != logged_tiles_ || drawn_triangles_ != logged_triangles_) {
            // What culling and the levels of detail leave, for measuring them (atoll -v).
            h.log(ATOLL_LOG_DEBUG, "water.draw: " + std::to_string(drawn_tiles_) + " of " +
                                       std::to_string(k_tiles * k_tiles) + " tiles, " +
                                       std::to_string(drawn_triangles_) + " triangles");
            logged_tiles_ = drawn_tiles_, logged_triangles_ = drawn_triangles_;
        }
        glDisable(GL_BLEND);
        glBlendFunc(GL_ONE, GL_ZERO);
        depth_target_.unbind(ctx);
        glBindSampler(0, 0);
        glBindTextureUnit(0, 0);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, k_wave_binding, 0);
        bindings_.unbind();
        if (environment) environment_.unbind();
    }

    // Whether the varyings of light_stage vertex fit the driver (a slot each for the position,
    // the normal, every per-vertex shadow and every light's terms); if not, the terms are
    // computed per fragment, and the log says so once per light count.
    bool vertex_light_terms_fit(uint32_t lights, uint32_t vertex_shadows) {
        if (!varying_limit_) { // the context's, asked once
            GLint out = 0, in = 0;
            glGetIntegerv(GL_MAX_VERTEX_OUTPUT_COMPONENTS, &out);
            glGetIntegerv(GL_MAX_FRAGMENT_INPUT_COMPONENTS, &in);
            varying_limit_ = std::min(out, in);
        }
        const int64_t needed = 4 * (2 + int64_t(vertex_shadows) + int64_t(lights)), limit = varying_limit_;
        if (needed <= limit) return true;
        if (lights != refused_lights_) {
            host().log(ATOLL_LOG_INFO, "water.light_stage is vertex, but " + std::to_string(lights) + " lights need " +
                                           std::to_string(needed) + " varying components, over this driver's " +
                                           std::to_string(limit) + ": their terms are computed per fragment");
            refused_lights_ = lights;
        }
        return false;
    }

    void draw_depth(const atoll_draw_context &dc) {
        if (!params_.get().cast_shadows) return;
        const Surface &s = surface();
        const std::string extra = model_defines(s);
        GLuint &program = depth_programs_[extra];
        if (!program)
            program = host().build_program(
                {{ATOLL_STAGE_VERTEX, "shaders/water.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/depth.frag"}}, extra);
        upload(program, s, dc.time);
        draw_grid(program, *dc.camera, s, false);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, k_wave_binding, 0);
    }

    atl::Settings<Params> params_;
    Surface surface_;
    uint64_t surface_generation_ = 0; // params_'s generation surface_ was derived at (0: none yet)
    std::vector<glm::vec4> packed_;
    GLuint vao_ = 0, waves_buffer_ = 0, depth_sampler_ = 0;
    std::map<int, GLuint> indices_;
    std::map<std::string, atl::lighting::Variants> variants_;
    std::map<std::string, GLuint> depth_programs_;
    atl::lighting::Bindings bindings_;
    atl::environment::Bindings environment_;
    atl::DepthTestedTarget depth_target_;
    std::array<int, k_tiles * k_tiles> levels_{};
    int drawn_tiles_ = 0, logged_tiles_ = -1;
    uint32_t refused_lights_ = 0; // the light count last logged as too many for vertex terms
    GLint varying_limit_ = 0;     // components a vertex may pass to a fragment (0: not asked yet)
    int64_t drawn_triangles_ = 0, logged_triangles_ = -1;
};

} // namespace

ATOLL_PLUGIN(Water)
