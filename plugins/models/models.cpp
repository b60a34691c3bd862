// Models: any number of glTF 2.0 models (the `model` entity kind), each file loaded, checked
// and uploaded once however many entities use it; lit by the lighting plugin when a scene has
// one (else a default sun), drawn into shadow maps through depth-phase drawables, and skinned
// and animated on the CPU (an animated caster re-renders shadow maps only while it moves).
#include "gltf_model.hpp"

#include "atoll/depth_tested.hpp"
#include "atoll/environment.hpp"
#include "atoll/gl.hpp"
#include "atoll/lighting.hpp"
#include "atoll/settings.hpp"

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace {

// The folder part of a scene-relative file name, with its slash ("" beside the scene).
std::string folder_of(const std::string &file) {
    const size_t slash = file.rfind('/');
    return slash == std::string::npos ? std::string() : file.substr(0, slash + 1);
}

// One animation of a file at one time: its nodes, and for a skinned or morphed file its own
// posed vertices, so entities of one file that play different animations each draw theirs.
struct Pose {
    bool valid = false;
    double time = 0.0;
    std::vector<glm::mat4> world;
    std::vector<models::Vertex> posed; // deformed files only
    GLuint vbo = 0;                    // deformed files: the posed vertices (else the file's own)
    glm::vec3 lo{0}, hi{0};
    bool has_bounds = false;
};

// One file, loaded and uploaded once; posed per (animation, time) on demand.
struct Loaded {
    std::unique_ptr<models::Model> model;
    std::string error; // why it was refused, repeated every frame until the entities change
    GLuint vao = 0, vbo = 0, ibo = 0;
    std::vector<GLuint> textures; // by image index, sRGB (colour)
    std::vector<GLuint> data;     // by image index, linear (metallic-roughness, normal, occlusion)
    std::vector<GLuint> samplers; // by glTF sampler, then the default one
    bool deformed = false;        // skinned or morphed: vertices re-uploaded per pose
    bool blended = false;         // has a primitive with an alphaMode BLEND material
    std::map<int, Pose> poses;    // by animation, -1 the rest pose
};

// What one instance of a primitive draws with (model.vert's per-instance attributes): the
// entity's and the node's matrix, and its normal matrix in three padded columns.
struct Instance {
    glm::mat4 model;
    glm::vec4 normal[3];
};

class Models final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.models",
                "Models",
                1,
                0,
                0,
                "Any number of glTF 2.0 models: loaded once per file, validated, lit, shadowed, skinned and animated.",
                {},
                {"geometry"}};
    }

    explicit Models(atl::Host &host)
        : Plugin(host),
          settings_(
              host,
              {atl::setting(&Settings::max_file_mib,
                            atl::int_param("max_file_mib", 64, 1, 4096,
                                           "Largest model or external buffer file, MiB; a larger one is refused "
                                           "before it is read.")),
               atl::setting(&Settings::max_vertices,
                            atl::int_param("max_vertices", 1 << 20, 1, 1 << 26,
                                           "Most vertices of one model; a model with more is refused from its "
                                           "accessor counts.")),
               atl::setting(&Settings::max_joints,
                            atl::int_param("max_joints", 256, 1, 65536, "Most joints of one skin.")),
               atl::setting(&Settings::max_texture_pixels,
                            atl::int_param("max_texture_pixels", 4096 * 4096, 1, 1 << 28,
                                           "Most pixels of one texture; a larger one is refused from its header.")),
               atl::setting(&Settings::brdf,
                            atl::bool_param("brdf", true,
                                            "Shade with the physically based BRDF and glTF's whole material (false: "
                                            "Blinn-Phong on the base colour alone).")),
               atl::setting(&Settings::debug_material,
                            atl::string_param("debug_material", "",
                                              "Switches one part of the material off, to show what it does (and that "
                                              "tests see it): no_normal_map, no_metallic (metallic 0), no_emissive, "
                                              "flip_tangents (bitangent sign turned over); empty: none."))}),
          kind_(host, "model", 1024, "A glTF 2.0 model (.gltf or .glb) placed in the scene.",
                {atl::setting(&Declared::file,
                              atl::string_param("file", "", "The .gltf or .glb file, relative to the scene's folder.")),
                 atl::setting(&Declared::position,
                              atl::vec3_param("position", ATOLL_PARAM_VEC3, {0, 0, 0}, 0, 0,
                                              "Where the model's origin goes, world units.", ATOLL_PARAM_NO_RANGE)),
                 atl::setting(&Declared::rotation,
                              atl::vec3_param("rotation", ATOLL_PARAM_VEC3, {0, 0, 0}, -360, 360,
                                              "Degrees about x, y and z (applied z, then x, then y).")),
                 atl::setting(&Declared::scale,
                              atl::vec3_param("scale", ATOLL_PARAM_VEC3, {1, 1, 1}, 1e-4, 1e6, "Scale along x, y, z.")),
                 atl::setting(&Declared::visible, atl::bool_param("visible", true, "Drawn in the colour pass.")),
                 atl::setting(&Declared::casts, atl::bool_param("casts_shadows", true, "Drawn into shadow maps.")),
                 atl::setting(&Declared::animation,
                              atl::int_param("animation", 0, -1, 1023,
                                             "Which of the file's animations plays, looped (-1: the rest pose; a "
                                             "model without animations always rests)."))}) {
        atl::load_gl(host);
        depth_program_ = host.build_program(
            {{ATOLL_STAGE_VERTEX, "shaders/model.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/depth.frag"}});
        atl::PassSpec spec{
            "models.draw", {"scene.color", "scene.depth"}, {"scene.color", "scene.depth"}, ATOLL_PASS_GEOMETRY};
        spec.order = 20; // after the terrain (0) and primitives (10): all depth-test against each other
        spec.optional_reads = lit_reads();
        host.add_pass(spec, [this](const atl::PassContext &ctx) {
            sync();
            const GLuint program = bind_lit(ctx);
            draw(ctx.camera(), program, k_opaque, ctx.time(), k_all);
            glDisable(GL_DEPTH_TEST); // draw() enables it, as drawables are depth-tested
            unbind_lit();
            if (!error_.empty()) throw atl::Error(error_); // after drawing the models that can be
        });
        // BLEND materials: a blended surface over the opaque scene, as the water is. Reading
        // scene.depth and writing only scene.color orders it after every pass that writes the
        // depth; it is depth-tested against that depth without writing it.
        atl::PassSpec blended{"models.blend", {"scene.color", "scene.depth"}, {"scene.color"}, ATOLL_PASS_GEOMETRY};
        blended.optional_reads = lit_reads();
        // Left out of the graph unless some visible model has a BLEND material.
        blended.enabled = [this] {
            sync();
            return any_blended();
        };
        host.add_pass(blended, [this](const atl::PassContext &ctx) {
            sync();
            const GLuint program = bind_lit(ctx);
            blend_target_.bind(ctx, GL_LESS);
            glEnable(GL_BLEND);
            glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
            draw(ctx.camera(), program, k_blended, ctx.time(), k_all);
            glDisable(GL_BLEND);
            glBlendFunc(GL_ONE, GL_ZERO);
            blend_target_.unbind(ctx);
            unbind_lit();
        });
        // Still and animated models are two drawables, so only animated ones (when any casts)
        // make shadow maps re-render every frame.
        host.add_drawable(
            "models.still", ATOLL_PHASE_DEPTH,
            [this](const atoll_draw_context &dc) { draw(*dc.camera, depth_program_, k_casters, dc.time, k_still); }, {},
            {}, 0,
            [this](const atoll_draw_context &dc, auto &mn, auto &mx) { return bounds(dc.time, k_still, mn, mx); });
        host.add_drawable(
            "models.animated", ATOLL_PHASE_DEPTH,
            [this](const atoll_draw_context &dc) { draw(*dc.camera, depth_program_, k_casters, dc.time, k_animated); },
            {}, {}, ATOLL_DRAWABLE_ANIMATED,
            [this](const atoll_draw_context &dc, auto &mn, auto &mx) { return bounds(dc.time, k_animated, mn, mx); });
    }

    ~Models() override {
        for (auto &[_, l] : files_) release(l);
        glDeleteProgram(depth_program_);
        glDeleteBuffers(1, &instance_vbo_);
    }

private:
    struct Settings {
        int64_t max_file_mib, max_vertices, max_joints, max_texture_pixels;
        bool brdf;
        std::string debug_material;
    };
    struct Declared {
        std::string file;
        std::array<float, 3> position, rotation, scale;
        bool visible, casts;
        int64_t animation;
    };
    enum Which : unsigned { k_still = 1, k_animated = 2, k_all = 3 };
    struct Placed {
        Loaded *file;
        glm::mat4 matrix;
        bool visible, casts;
        int animation; // -1 when it rests
    };

    static void release(Loaded &l) {
        glDeleteVertexArrays(1, &l.vao);
        glDeleteBuffers(1, &l.vbo);
        glDeleteBuffers(1, &l.ibo);
        for (const auto &[_, pose] : l.poses)
            if (pose.vbo != l.vbo) glDeleteBuffers(1, &pose.vbo);
        if (!l.textures.empty()) glDeleteTextures(GLsizei(l.textures.size()), l.textures.data());
        if (!l.data.empty()) glDeleteTextures(GLsizei(l.data.size()), l.data.data());
        if (!l.samplers.empty()) glDeleteSamplers(GLsizei(l.samplers.size()), l.samplers.data());
        l = Loaded{};
    }

    static models::Limits limits(const Settings &s) {
        models::Limits lim;
        lim.max_file_bytes = uint64_t(s.max_file_mib) << 20;
        lim.max_vertices = uint64_t(s.max_vertices);
        lim.max_joints = uint32_t(s.max_joints);
        lim.max_texture_pixels = uint64_t(s.max_texture_pixels);
        return lim;
    }

    // Entities and files, re-read when the parameters (entity edits included) change. A file is
    // loaded once, for every entity that names it. A refused entity is left out and its reason
    // kept in error_: the colour pass draws the rest, then fails with it.
    void sync() {
        try {
            sync_entities();
        } catch (const std::exception &e) {
            error_ = e.what();
            placed_.clear();
        }
    }
    void sync_entities() {
        const uint64_t generation = settings_.generation() + kind_.generation(); // both only grow
        if (synced_ && generation == generation_) return;
        synced_ = true, generation_ = generation, error_.clear();
        placed_.clear();
        const Settings &settings = settings_.get();
        const models::Limits lim = limits(settings);
        const std::string &debug = settings.debug_material;
        if (debug != "" && debug != "no_normal_map" && debug != "no_metallic" && debug != "no_emissive" &&
            debug != "flip_tangents") {
            refuse("models: debug_material is '" + debug +
                   "'; use no_normal_map, no_metallic, no_emissive, flip_tangents or \"\"");
            return;
        }
        // Flipped tangents are uploaded flipped: the files are uploaded again.
        if (lim.max_file_bytes != limits_.max_file_bytes || lim.max_vertices != limits_.max_vertices ||
            lim.max_joints != limits_.max_joints || lim.max_texture_pixels != limits_.max_texture_pixels ||
            (debug == "flip_tangents") != (debug_ == "flip_tangents")) {
            for (auto &[_, l] : files_) release(l);
            files_.clear();
            limits_ = lim;
        }
        debug_ = debug;
        for (auto it = files_.begin(); it != files_.end();) // a refused file is tried again
            if (!it->second.model) it = files_.erase(it);
            else ++it;
        for (const auto &e : kind_.get()) {
            const Declared &d = e.value;
            const std::string &file = d.file;
            if (file.empty()) {
                refuse("models: model '" + e.name +
                       "' has no file; set its \"file\" to a .gltf or .glb beside the scene");
                continue;
            }
            Loaded &l = load(file);
            if (!l.model) {
                refuse("models: model '" + e.name + "': " + l.error);
                continue;
            }
            const auto &p = d.position, &r = d.rotation, &s = d.scale;
            glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(p[0], p[1], p[2]));
            m = glm::rotate(m, glm::radians(r[1]), glm::vec3(0, 1, 0));
            m = glm::rotate(m, glm::radians(r[0]), glm::vec3(1, 0, 0));
            m = glm::rotate(m, glm::radians(r[2]), glm::vec3(0, 0, 1));
            m = glm::scale(m, glm::vec3(s[0], s[1], s[2]));
            int animation = int(d.animation);
            const int count = int(l.model->animations.size());
            if (animation >= count && count > 0) {
                refuse("models: model '" + e.name + "': animation " + std::to_string(animation) + " does not exist; " +
                       file + " has " + std::to_string(count) + " (0.." + std::to_string(count - 1) +
                       ", or -1 for the rest pose)");
                continue;
            }
            if (animation >= count || (animation >= 0 && !(l.model->animations[size_t(animation)].duration > 0)))
                animation = -1;
            placed_.push_back({&l, m, d.visible, d.casts, animation});
        }
    }

    void refuse(const std::string &why) { error_ += (error_.empty() ? "" : "; ") + why; }

    Loaded &load(const std::string &file) {
        auto [it, fresh] = files_.try_emplace(file);
        Loaded &l = it->second;
        if (!fresh) return l;
        const std::string dir = folder_of(file);
        glFinish(); // the frame's earlier GL work is not the load's (a load happens once per file)
        const auto start = std::chrono::steady_clock::now();
        try {
            const auto bytes = host().read_file("scene:" + file, limits_.max_file_bytes);
            auto read = [&](const std::string &uri, uint64_t max_bytes) {
                return host().read_file("scene:" + dir + uri, max_bytes);
            };
            auto decode = [&](const std::string &name, const std::vector<unsigned char> &encoded, uint64_t max_pixels) {
                const atl::Image image = host().decode_image(encoded.data(), encoded.size(), name, max_pixels);
                const atoll_image &raw = image.raw();
                models::Texture t;
                t.width = raw.width, t.height = raw.height;
                t.rgba.resize(size_t(raw.width) * raw.height * 4);
                // Grey and grey + alpha spread to RGB; a missing alpha is opaque.
                const uint32_t n = raw.channels;
                for (size_t i = 0; i < size_t(raw.width) * raw.height; ++i) {
                    const float *px = raw.pixels + i * n;
                    const float rgba[4] = {px[0], n >= 3 ? px[1] : px[0], n >= 3 ? px[2] : px[0],
                                           n == 4   ? px[3]
                                           : n == 2 ? px[1]
                                                    : 1.0f};
                    for (int c = 0; c < 4; ++c)
                        t.rgba[i * 4 + size_t(c)] =
                            std::isfinite(rgba[c]) ? uint8_t(std::lround(std::clamp(rgba[c], 0.0f, 1.0f) * 255.0f)) : 0;
                }
                return t;
            };
            l.model = std::make_unique<models::Model>(models::load_model(file, bytes, limits_, read, decode));
        } catch (const std::exception &e) {
            l.error = e.what();
            return l;
        }
        for (const auto &w : l.model->warnings) host().log(ATOLL_LOG_WARNING, "models: " + w);
        const auto parsed = std::chrono::steady_clock::now();
        upload(l);
        glFinish(); // the upload belongs to the load time
        using ms = std::chrono::duration<double, std::milli>;
        char text[160];
        std::snprintf(text, sizeof text,
                      "%zu vertices, %zu triangles, %zu textures, %zu animations in %.1f ms (read and checked %.1f, "
                      "uploaded %.1f)",
                      l.model->vertices.size(), l.model->indices.size() / 3, l.model->textures.size(),
                      l.model->animations.size(), ms(std::chrono::steady_clock::now() - start).count(),
                      ms(parsed - start).count(), ms(std::chrono::steady_clock::now() - parsed).count());
        host().log(ATOLL_LOG_INFO, "models: loaded " + file + ": " + text);
        return l;
    }

    void upload(Loaded &l) {
        const models::Model &m = *l.model;
        l.deformed = !m.skinning.empty() || !m.morphs.empty();
        for (const auto &prim : m.primitives)
            l.blended = l.blended || (prim.material >= 0 && m.materials[size_t(prim.material)].blend);
        if (debug_ == "flip_tangents") // before the pose copies them
            for (auto &v : l.model->vertices) v.tangent[3] = -v.tangent[3];
        glCreateBuffers(1, &l.vbo);
        glNamedBufferStorage(l.vbo, GLsizeiptr(std::max<size_t>(1, m.vertices.size()) * sizeof(models::Vertex)),
                             m.vertices.empty() ? nullptr : m.vertices.data(), 0);
        glCreateBuffers(1, &l.ibo);
        glNamedBufferStorage(l.ibo, GLsizeiptr(std::max<size_t>(1, m.indices.size()) * sizeof(uint32_t)),
                             m.indices.empty() ? nullptr : m.indices.data(), 0);
        glCreateVertexArrays(1, &l.vao);
        glVertexArrayVertexBuffer(l.vao, 0, l.vbo, 0, sizeof(models::Vertex));
        glVertexArrayElementBuffer(l.vao, l.ibo);
        const GLint sizes[] = {3, 3, 2, 2, 4, 4};
        const GLuint offsets[] = {offsetof(models::Vertex, position), offsetof(models::Vertex, normal),
                                  offsetof(models::Vertex, uv),       offsetof(models::Vertex, uv1),
                                  offsetof(models::Vertex, color),    offsetof(models::Vertex, tangent)};
        for (GLuint a = 0; a < 6; ++a) {
            glEnableVertexArrayAttrib(l.vao, a);
            glVertexArrayAttribFormat(l.vao, a, sizes[a], GL_FLOAT, GL_FALSE, offsets[a]);
            glVertexArrayAttribBinding(l.vao, a, 0);
        }
        // Binding 1: one Instance per drawn copy (locations 6-9 the model matrix, 10-12 the
        // normal matrix), so the entities sharing a file draw each primitive in one call.
        for (GLuint a = 6; a < 13; ++a) {
            glEnableVertexArrayAttrib(l.vao, a);
            glVertexArrayAttribFormat(l.vao, a, a < 10 ? 4 : 3, GL_FLOAT, GL_FALSE,
                                      a < 10 ? GLuint(offsetof(Instance, model) + 16 * (a - 6))
                                             : GLuint(offsetof(Instance, normal) + 16 * (a - 10)));
            glVertexArrayAttribBinding(l.vao, a, 1);
        }
        glVertexArrayBindingDivisor(l.vao, 1, 1);
        l.textures.assign(m.textures.size(), 0);
        l.data.assign(m.textures.size(), 0);
        for (size_t k = 0; k < m.textures.size(); ++k) {
            const auto &t = m.textures[k];
            if (t.rgba.empty()) continue; // an image no material uses
            if (t.srgb) l.textures[k] = upload_texture(t, true);
            if (t.linear) l.data[k] = upload_texture(t, false);
        }
        // One image may be read through several samplers (TextureSettingsTest does), so filters
        // and wrap modes live in sampler objects; every texture has its whole mip chain, and a
        // sampler whose minFilter has no mipmap reads level 0 only.
        std::vector<models::Sampler> samplers = m.samplers;
        samplers.push_back(models::Sampler{});
        l.samplers.assign(samplers.size(), 0);
        glCreateSamplers(GLsizei(samplers.size()), l.samplers.data());
        for (size_t k = 0; k < samplers.size(); ++k) {
            glSamplerParameteri(l.samplers[k], GL_TEXTURE_MIN_FILTER, samplers[k].min_filter);
            glSamplerParameteri(l.samplers[k], GL_TEXTURE_MAG_FILTER, samplers[k].mag_filter);
            glSamplerParameteri(l.samplers[k], GL_TEXTURE_WRAP_S, samplers[k].wrap_s);
            glSamplerParameteri(l.samplers[k], GL_TEXTURE_WRAP_T, samplers[k].wrap_t);
        }
        // The CPU copy of the pixels is not needed once uploaded.
        for (auto &t : l.model->textures) std::vector<uint8_t>().swap(t.rgba);
        pose(l, -1, 0.0);
    }

    // One image with its whole mip chain: colour as sRGB (decoded by the sampler), data as
    // plain RGBA8. Mip levels are averaged here (colour in linear light): llvmpipe's
    // glGenerateTextureMipmap is far slower than this on the CPU.
    static GLuint upload_texture(const models::Texture &t, bool srgb) {
        GLuint tex = 0;
        glCreateTextures(GL_TEXTURE_2D, 1, &tex);
        const GLsizei levels = GLsizei(1 + std::floor(std::log2(double(std::max(t.width, t.height)))));
        glTextureStorage2D(tex, levels, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, GLsizei(t.width), GLsizei(t.height));
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        std::vector<uint8_t> level = t.rgba;
        uint32_t w = t.width, h = t.height;
        for (GLint k = 0; k < levels; ++k) {
            glTextureSubImage2D(tex, k, 0, 0, GLsizei(w), GLsizei(h), GL_RGBA, GL_UNSIGNED_BYTE, level.data());
            if (k + 1 < levels) level = half_size(level, w, h, srgb);
        }
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        return tex;
    }

    // The next mip level of an RGBA8 image: 2x2 (or 2x1, 1x2 at an odd edge) texels averaged,
    // sRGB-encoded colour in linear light, data and alpha linearly; w and h become the new size.
    static std::vector<uint8_t> half_size(const std::vector<uint8_t> &src, uint32_t &w, uint32_t &h, bool srgb) {
        static const auto to_linear = [] {
            std::array<float, 256> t{};
            for (int i = 0; i < 256; ++i) {
                const float c = float(i) / 255.0f;
                t[size_t(i)] = c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
            }
            return t;
        }();
        // The linear value where the 8-bit code steps from k - 1 to k: the code of l is the
        // number of steps at or below it: rounding the encoded l to 1/255 (237 of the 10^9 floats
        // in [0, 1], each on a step, come out one code higher), by a binary search instead of a
        // pow per channel.
        static const auto steps = [] {
            std::array<float, 255> t{};
            for (int k = 1; k < 256; ++k) {
                const double c = (k - 0.5) / 255.0;
                t[size_t(k - 1)] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
            }
            return t;
        }();
        auto to_srgb = [](float l) { return uint8_t(std::upper_bound(steps.begin(), steps.end(), l) - steps.begin()); };
        const uint32_t nw = std::max(1u, w / 2), nh = std::max(1u, h / 2);
        std::vector<uint8_t> dst(size_t(nw) * nh * 4);
        for (uint32_t y = 0; y < nh; ++y)
            for (uint32_t x = 0; x < nw; ++x) {
                float sum[4] = {0, 0, 0, 0};
                int n = 0;
                for (uint32_t dy = 0; dy < 2; ++dy)
                    for (uint32_t dx = 0; dx < 2; ++dx) {
                        const uint32_t sx = std::min(w - 1, 2 * x + dx), sy = std::min(h - 1, 2 * y + dy);
                        const uint8_t *p = &src[(size_t(sy) * w + sx) * 4];
                        for (int c = 0; c < 3; ++c) sum[c] += srgb ? to_linear[p[c]] : float(p[c]) / 255.0f;
                        sum[3] += float(p[3]) / 255.0f;
                        ++n;
                    }
                uint8_t *q = &dst[(size_t(y) * nw + x) * 4];
                for (int c = 0; c < 3; ++c)
                    q[c] = srgb ? to_srgb(sum[c] / float(n)) : uint8_t(std::lround(sum[c] / float(n) * 255.0f));
                q[3] = uint8_t(std::lround(sum[3] / float(n) * 255.0f));
            }
        w = nw, h = nh;
        return dst;
    }

    // Nodes (and skinned vertices, uploaded) for one animation at one time, kept until asked
    // for another time: the colour pass and every shadow map of a frame share one pose, and
    // every entity playing that animation.
    Pose &pose(Loaded &l, int animation, double time) {
        if (animation < 0) time = 0.0;
        Pose &p = l.poses[animation];
        if (p.valid && p.time == time) return p;
        p.world = models::pose_nodes(*l.model, animation, time);
        if (l.deformed) {
            const auto weights = models::pose_weights(*l.model, animation, time);
            models::skin_vertices(*l.model, p.world, p.posed, &weights);
            const auto bytes = GLsizeiptr(std::max<size_t>(1, p.posed.size()) * sizeof(models::Vertex));
            if (!p.vbo) {
                glCreateBuffers(1, &p.vbo);
                glNamedBufferStorage(p.vbo, bytes, nullptr, GL_DYNAMIC_STORAGE_BIT);
            }
            if (!p.posed.empty()) glNamedBufferSubData(p.vbo, 0, bytes, p.posed.data());
        } else p.vbo = l.vbo;
        p.has_bounds = models::model_bounds(*l.model, p.world, l.deformed ? p.posed : l.model->vertices, p.lo, p.hi);
        p.valid = true, p.time = time;
        return p;
    }

    static bool wanted(const Placed &p, unsigned which) {
        return (which & (p.animation >= 0 ? k_animated : k_still)) != 0;
    }

    bool bounds(double time, unsigned which, std::array<float, 3> &mn, std::array<float, 3> &mx) {
        sync();
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        bool any = false;
        for (const Placed &p : placed_) {
            if (!p.casts || !wanted(p, which)) continue;
            const Pose &posed = pose(*p.file, p.animation, time);
            if (!posed.has_bounds) continue;
            for (int c = 0; c < 8; ++c) {
                const glm::vec3 corner((c & 1) ? posed.hi.x : posed.lo.x, (c & 2) ? posed.hi.y : posed.lo.y,
                                       (c & 4) ? posed.hi.z : posed.lo.z);
                const glm::vec3 w = glm::vec3(p.matrix * glm::vec4(corner, 1.0f));
                lo = glm::min(lo, w), hi = glm::max(hi, w);
            }
            any = true;
        }
        for (int k = 0; k < 3; ++k) mn[size_t(k)] = lo[k], mx[size_t(k)] = hi[k];
        return any;
    }

    // What a pass draws: the colour pass the opaque and masked primitives, the blended pass the
    // BLEND ones, shadow maps all of them (a translucent surface casts as if opaque).
    enum Layer { k_opaque, k_blended, k_casters };

    void draw(const atoll_camera &cam, GLuint program, Layer layer, double time, unsigned which) {
        sync();
        const bool lit = layer != k_casters;
        auto loc = [&](const char *n) { return glGetUniformLocation(program, n); };
        const glm::mat4 view = glm::make_mat4(cam.view);
        const glm::mat4 vp = glm::make_mat4(cam.projection) * view;
        glProgramUniformMatrix4fv(program, loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
        glProgramUniform1i(program, loc("u_base_texture"), 0);
        if (lit) {
            const GLint units[4] = {1, 2, 3, 4};
            glProgramUniform1iv(program, loc("u_maps"), 4, units);
            glProgramUniform3f(program, loc("u_eye"), cam.position[0], cam.position[1], cam.position[2]);
            glProgramUniform3fv(program, loc("u_to_light"), 1, atl::lighting::k_default_sun_direction.data());
            glProgramUniform3fv(program, loc("u_light_color"), 1, atl::lighting::k_default_sun_color.data());
            glProgramUniform3fv(program, loc("u_ambient"), 1, atl::lighting::k_default_ambient.data());
            glProgramUniform1i(program, loc("u_blend"), layer == k_blended ? 1 : 0);
        }
        glUseProgram(program);
        if (layer != k_blended) { // the blended pass's target has set its own depth state
            glEnable(GL_DEPTH_TEST);
            glDepthFunc(GL_LESS);
            glDepthMask(GL_TRUE);
        }
        // Shadow maps draw both faces of every material (a single-sided wall still casts).
        glCullFace(GL_BACK);
        struct Item {
            const Loaded *file;
            const Pose *pose;
            uint32_t primitive;
            bool mirrored; // a mirroring transform turns the winding over (glTF 2.0, 3.7.4)
            float depth;   // view-space z of the primitive's bounds centre: blended ones sort on it
            glm::mat4 model;
            size_t run = 0; // the instanced call that draws it
        };
        std::vector<Item> items;
        for (const Placed &p : placed_) {
            if (!wanted(p, which) || !(lit ? p.visible : p.casts)) continue;
            const Loaded &l = *p.file;
            const Pose &posed = pose(*p.file, p.animation, time);
            const models::Model &m = *l.model;
            for (const models::Draw &d : m.draws)
                for (uint32_t k : d.primitives) {
                    const models::Primitive &prim = m.primitives[k];
                    const bool blend = prim.material >= 0 && m.materials[size_t(prim.material)].blend;
                    if ((layer == k_opaque && blend) || (layer == k_blended && !blend)) continue;
                    const glm::mat4 model = prim.skinned ? p.matrix : p.matrix * posed.world[size_t(d.node)];
                    const glm::vec3 centre =
                        0.5f * (prim.lo + prim.hi); // bind pose: a skinned one's centre is approximate
                    items.push_back({&l, &posed, k, glm::determinant(glm::mat3(model)) < 0.0f,
                                     (view * model * glm::vec4(centre, 1.0f)).z, model});
                }
        }
        // Blended ones back to front, one call each (view-space z is negative in front of the
        // camera); the others gathered into one instanced call per primitive, pose and winding,
        // the calls in the order each first appears (so the draw order, and with it every depth
        // tie, follows the entities').
        if (layer == k_blended) {
            for (size_t i = 0; i < items.size(); ++i) items[i].run = i;
            std::stable_sort(items.begin(), items.end(),
                             [](const Item &a, const Item &b) { return a.depth < b.depth; });
        } else {
            std::map<std::tuple<const Loaded *, const Pose *, uint32_t, bool>, size_t> runs;
            for (Item &it : items)
                it.run = runs.emplace(std::tie(it.file, it.pose, it.primitive, it.mirrored), runs.size()).first->second;
            std::stable_sort(items.begin(), items.end(), [](const Item &a, const Item &b) { return a.run < b.run; });
        }
        instances_.resize(items.size());
        for (size_t i = 0; i < items.size(); ++i) {
            const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(items[i].model)));
            instances_[i] = {items[i].model, {glm::vec4(nm[0], 0.0f), glm::vec4(nm[1], 0.0f), glm::vec4(nm[2], 0.0f)}};
        }
        if (!instance_vbo_) glCreateBuffers(1, &instance_vbo_);
        glNamedBufferData(instance_vbo_, GLsizeiptr(std::max<size_t>(1, instances_.size()) * sizeof(Instance)),
                          instances_.empty() ? nullptr : instances_.data(), GL_STREAM_DRAW);
        for (size_t first = 0, end = 0; first < items.size(); first = end) {
            end = first + 1;
            while (end < items.size() && items[end].run == items[first].run) ++end;
            const Item &it = items[first];
            const Loaded &l = *it.file;
            const models::Model &m = *l.model;
            const models::Primitive &prim = m.primitives[it.primitive];
            glBindVertexArray(l.vao);
            glVertexArrayVertexBuffer(l.vao, 0, it.pose->vbo, 0, sizeof(models::Vertex));
            glVertexArrayVertexBuffer(l.vao, 1, instance_vbo_, 0, sizeof(Instance));
            const models::Material mat = prim.material >= 0 ? m.materials[size_t(prim.material)] : models::Material{};
            const GLuint tex = mat.texture >= 0 ? l.textures[size_t(mat.texture)] : 0;
            if (lit && !mat.double_sided) glEnable(GL_CULL_FACE);
            else glDisable(GL_CULL_FACE);
            glFrontFace(it.mirrored ? GL_CW : GL_CCW);
            glProgramUniform1i(program, loc("u_uv_set"), mat.tex_coord);
            glProgramUniformMatrix3fv(program, loc("u_uv_transform"), 1, GL_FALSE, glm::value_ptr(mat.uv_transform));
            glBindSampler(0, l.samplers[mat.sampler >= 0 ? size_t(mat.sampler) : l.samplers.size() - 1]);
            glProgramUniform4fv(program, loc("u_base_color"), 1, glm::value_ptr(mat.base_color));
            glProgramUniform1i(program, loc("u_has_texture"), tex ? 1 : 0);
            glProgramUniform1f(program, loc("u_cutoff"), mat.mask ? mat.cutoff : -1.0f);
            glBindTextureUnit(0, tex);
            if (lit) material_maps(program, l, mat);
            glDrawElementsInstancedBaseInstance(
                GL_TRIANGLES, GLsizei(prim.index_count), GL_UNSIGNED_INT,
                reinterpret_cast<const void *>(uintptr_t(prim.first_index) * sizeof(uint32_t)), GLsizei(end - first),
                GLuint(first));
        }
        for (GLuint unit = 0; unit <= 4; ++unit) glBindTextureUnit(unit, 0), glBindSampler(unit, 0);
        glDisable(GL_CULL_FACE);
        glFrontFace(GL_CCW);
        glBindVertexArray(0);
        glUseProgram(0);
    }

    // The metallic-roughness, normal, occlusion and emissive textures at units 1..4 with their
    // samplers, texCoords and transforms, and the factors; debug_material switches one off.
    void material_maps(GLuint program, const Loaded &l, const models::Material &mat) {
        auto loc = [&](const char *n) { return glGetUniformLocation(program, n); };
        const models::TextureRef *maps[4] = {&mat.metallic_roughness, &mat.normal, &mat.occlusion, &mat.emissive_map};
        GLint has[4], sets[4];
        glm::mat3 transforms[4];
        for (int i = 0; i < 4; ++i) {
            const models::TextureRef &r = *maps[i];
            const GLuint tex = r.texture < 0 ? 0 : i == 3 ? l.textures[size_t(r.texture)] : l.data[size_t(r.texture)];
            has[i] = tex != 0 && !(i == 1 && debug_ == "no_normal_map") && !(i == 3 && debug_ == "no_emissive");
            sets[i] = r.tex_coord;
            transforms[i] = r.uv_transform;
            glBindTextureUnit(GLuint(1 + i), tex);
            glBindSampler(GLuint(1 + i), l.samplers[r.sampler >= 0 ? size_t(r.sampler) : l.samplers.size() - 1]);
        }
        glProgramUniform1iv(program, loc("u_has_map"), 4, has);
        glProgramUniform1iv(program, loc("u_map_uv_set"), 4, sets);
        glProgramUniformMatrix3fv(program, loc("u_map_uv_transform"), 4, GL_FALSE, glm::value_ptr(transforms[0]));
        glProgramUniform1f(program, loc("u_metallic"), debug_ == "no_metallic" ? 0.0f : mat.metallic);
        glProgramUniform1f(program, loc("u_roughness"), mat.roughness);
        glProgramUniform1f(program, loc("u_normal_scale"), mat.normal_scale);
        glProgramUniform1f(program, loc("u_occlusion_strength"), mat.occlusion_strength);
        const glm::vec3 emissive = debug_ == "no_emissive" ? glm::vec3(0.0f) : mat.emissive;
        glProgramUniform3fv(program, loc("u_emissive"), 1, glm::value_ptr(emissive));
    }

    // The lights and shadows of a lighting plugin, and the sky's environment, when loaded.
    static std::vector<std::string> lit_reads() {
        auto reads = atl::lighting::k_optional_reads;
        reads.insert(reads.end(), atl::environment::k_optional_reads.begin(), atl::environment::k_optional_reads.end());
        return reads;
    }

    // The lit program for the lighting contract's features, the environment's presence and the
    // reflection model, built on first use, with what it reads bound. The environment lights
    // only the BRDF: Blinn-Phong has no roughness to prefilter by.
    GLuint bind_lit(const atl::PassContext &ctx) {
        const bool brdf = settings_.get().brdf;
        const auto f = atl::lighting::features(ctx);
        environment_bound_ = brdf && atl::environment::available(ctx);
        const GLuint program = variants_[brdf ? 1 + environment_bound_ : 0].get(f, [&](const std::string &defines) {
            return host().build_program(
                {{ATOLL_STAGE_VERTEX, "shaders/model.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/model.frag"}},
                defines + (brdf ? atl::environment::defines(environment_bound_) : "#define MODELS_BLINN_PHONG 1\n"));
        });
        bindings_.bind(ctx, f);
        if (environment_bound_) environment_.bind(ctx);
        return program;
    }
    void unbind_lit() {
        if (environment_bound_) environment_.unbind();
        bindings_.unbind();
    }

    // Whether any visible entity's file has a BLEND primitive: the blended pass is skipped else.
    bool any_blended() const {
        for (const Placed &p : placed_)
            if (p.visible && p.file->blended) return true;
        return false;
    }

    atl::Settings<Settings> settings_;
    atl::Entities<Declared> kind_;
    std::string debug_; // debug_material as last synced
    std::map<std::string, Loaded> files_;
    std::vector<Placed> placed_;
    models::Limits limits_;
    bool synced_ = false;
    uint64_t generation_ = 0;
    std::string error_;
    GLuint depth_program_ = 0;
    GLuint instance_vbo_ = 0;
    std::vector<Instance> instances_;     // this draw's, in the order of its calls
    atl::lighting::Variants variants_[3]; // Blinn-Phong, the BRDF, the BRDF and the environment
    atl::lighting::Bindings bindings_;
    atl::environment::Bindings environment_;
    bool environment_bound_ = false;
    atl::DepthTestedTarget blend_target_;
};

} // namespace

ATOLL_PLUGIN(Models)
