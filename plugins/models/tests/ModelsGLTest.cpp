// The models plugin in the host: the three Khronos samples lit and shadowed (golden image and
// its mutations), the Fox walking, a file shared by many entities loaded once and drawn
// instanced like copies of it, refused files failing the frame with the file's name, and the
// animated Fox as the only reason shadow maps re-render.
#include "gl_test_support.hpp"

#include "image/image.hpp"
#include "scene/scene_file.hpp"

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {
// Scenes are written beside a copy of scenes/models/, as model files are relative to the scene.
fs::path work_dir() {
    static const fs::path dir = [] {
        const fs::path d = fs::temp_directory_path() / ("atoll-models-" + std::to_string(::getpid()));
        fs::create_directories(d);
        fs::copy(source_dir() / "scenes/models", d / "models",
                 fs::copy_options::recursive | fs::copy_options::overwrite_existing);
        return d;
    }();
    return dir;
}

const std::string k_models = R"("models": {"entities": {"model": [
    {"name": "box", "file": "models/Box/Box.gltf", "position": [-2.2, 0.5, 0], "rotation": [0, 20, 0]},
    {"name": "textured", "file": "models/BoxTextured/BoxTextured.gltf", "position": [0, 0.5, 0.4], "rotation": [0, -25, 0]},
    {"name": "fox", "file": "models/Fox/Fox.gltf", "position": [2.0, 0, 0], "rotation": [0, -60, 0], "scale": [0.015, 0.015, 0.015], "animation": 1}]}})";
const std::string k_lighting =
    R"("lighting": {"params": {"shadow_center": [0, 0.5, 0], "shadow_radius": 5, "shadow_map_size": "1024"},
    "entities": {"directional_light": [{"name": "sun", "direction": [0.5, -0.8, -0.4]},
    {"name": "fill", "direction": [-0.7, -0.45, -0.25], "intensity": 0.5, "shadows": false}]}})";

std::unique_ptr<atl::host::Engine> scene_host(const std::string &plugins, std::vector<std::string> assignments = {}) {
    const fs::path p = work_dir() / "scene.json";
    std::ofstream(p) << R"({"atoll_scene": 1, "output": {"width": 160, "height": 90},
      "camera": {"position": [0, 3.2, 6.5], "target": [0, 0.6, 0], "fov_y_degrees": 50, "near": 0.1, "far": 100},
      "plugins": {"org.atoll.test.clear": {}, "primitives": {"entities": {"plane": [{"name": "ground", "position": [0, 0, 0], "size": 12}]}}, )"
                     << plugins << "}}";
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir(), test_plugin_dir()}));
    host->apply_scene(atl::scene::load_scene_file(p.string()));
    // "+plugin.kind[name]" adds an entity, "-plugin.kind[name]" removes one, as --add and --remove.
    for (const auto &a : assignments) {
        if (a[0] == '+' || a[0] == '-') host->apply_entity_command(a.substr(1), a[0] == '+');
        else host->apply_assignment(a);
    }
    return host;
}
atl::image::Image render(const std::string &plugins, std::vector<std::string> assignments = {}, double time = 0.5) {
    auto host = scene_host(plugins, std::move(assignments));
    host->render_frame(time, 0);
    return host->read_resource("scene.color");
}
size_t differing(const atl::image::Image &a, const atl::image::Image &b) {
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); i += 4)
        n += std::abs(a.pixels[i] - b.pixels[i]) + std::abs(a.pixels[i + 1] - b.pixels[i + 1]) > 0.02f;
    return n;
}
const atl::host::PassTiming *find(const atl::host::FrameStats &s, const std::string &name) {
    for (const auto &p : s.passes)
        if (p.name == name) return &p;
    return nullptr;
}
// Bit-exact on llvmpipe run to run; below the smallest mutation that must fail (see below).
constexpr float k_golden_max = 10.0f;
constexpr double k_golden_mean = 0.1;
const fs::path k_golden = source_dir() / "plugins/models/tests/golden/models.png";
} // namespace

TEST(ModelsGLTest, DrawsTheSamplesUnderTheDefaultSun) {
    const auto none = render("\"_x\": {}");
    const auto models = render(k_models);
    for (float v : models.pixels) ASSERT_TRUE(std::isfinite(v));
    EXPECT_GT(differing(none, models), 160u * 90u / 20) << "the three models should cover a twentieth of the view";
}

TEST(ModelsGLTest, MatchesGoldenImage) {
    const auto r = compare_golden(render(k_models + ", " + k_lighting), k_golden, k_golden_max, k_golden_mean);
    std::printf("%s\n", r.message.c_str());
    EXPECT_TRUE(r.pass) << r.message;
}

TEST(ModelsGLTest, GoldenFailsWhenTheFeatureBreaks) {
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) GTEST_SKIP();
    const std::vector<std::vector<std::string>> mutations = {
        {"lighting.directional_light[sun].shadows=false"},
        {"models.model[fox].animation=-1"}, // the rest pose instead of the walk
        {"models.model[fox].casts_shadows=false"},
        {"models.model[textured].file=models/Box/Box.gltf"}, // no texture
        {"models.model[box].position=-2.2,0.6,0"},
        {"models.model[box].rotation=0,30,0"},
        {"models.model[textured].scale=1,1.1,1"},
        {"-models.model[fox]"},
        {"models.brdf=false"}, // Blinn-Phong instead of the BRDF
    };
    for (const auto &m : mutations) {
        const auto r =
            compare_golden(render(k_models + ", " + k_lighting, m), k_golden, k_golden_max, k_golden_mean, true);
        std::printf("mutation %s: %s\n", m[0].c_str(), r.message.c_str());
        EXPECT_FALSE(r.pass) << m[0] << " still matches the golden: " << r.message;
    }
    const auto later =
        compare_golden(render(k_models + ", " + k_lighting, {}, 0.9), k_golden, k_golden_max, k_golden_mean, true);
    std::printf("mutation time 0.9 s: %s\n", later.message.c_str());
    EXPECT_FALSE(later.pass) << "the Fox at another time still matches the golden: " << later.message;
}

TEST(ModelsGLTest, TheFoxWalks) {
    const auto a = render(k_models, {}, 0.2), b = render(k_models, {}, 0.6),
               rest_a = render(k_models, {"models.model[fox].animation=-1"}, 0.2),
               rest_b = render(k_models, {"models.model[fox].animation=-1"}, 0.6);
    EXPECT_GT(differing(a, b), 20u) << "the walk moves the legs";
    EXPECT_EQ(differing(rest_a, rest_b), 0u) << "the rest pose does not move";
}

// Forty entities of one file: it is loaded (and logged) once, and the image changes with them.
TEST(ModelsGLTest, AFileSharedByEntitiesIsLoadedOnce) {
    std::vector<std::string> edits;
    for (int k = 0; k < 40; ++k) {
        const std::string name = "models.model[b" + std::to_string(k) + "]";
        edits.push_back("+" + name);
        edits.push_back(name + ".file=models/Box/Box.gltf");
        edits.push_back(name + ".position=" + std::to_string(-4.0 + 0.2 * k) + ",2,-2");
        edits.push_back(name + ".scale=0.15,0.15,0.15");
    }
    LogCapture log;
    const auto many = render(k_models, edits);
    size_t loads = 0;
    for (const auto &l : log.lines()) loads += l.find("loaded models/Box/Box.gltf") != std::string::npos;
    EXPECT_EQ(loads, 1u) << log.all();
    EXPECT_GT(differing(many, render(k_models)), 100u);
}

// Entities sharing a file are drawn instanced, one call per primitive and pose, each in its own
// pose: the same pixels, bit for bit, as each entity reading a copy of the file of its own (one
// non-instanced draw each). Three Foxes playing two animations (two share a pose) and two crates.
TEST(ModelsGLTest, EntitiesSharingAFileDrawAsCopiesOfItWould) {
    const fs::path fox = work_dir() / "models/Fox", box = work_dir() / "models/BoxTextured";
    fs::copy_file(fox / "Fox.gltf", fox / "Fox2.gltf", fs::copy_options::overwrite_existing);
    fs::copy_file(fox / "Fox.gltf", fox / "Fox3.gltf", fs::copy_options::overwrite_existing);
    fs::copy_file(box / "BoxTextured.gltf", box / "BoxTextured2.gltf", fs::copy_options::overwrite_existing);
    auto scene = [](const std::string &fox2, const std::string &fox3, const std::string &box2) {
        return R"("models": {"entities": {"model": [
            {"name": "a", "file": "models/Fox/Fox.gltf", "position": [-2.2, 0, 0], "rotation": [0, -60, 0], "scale": [0.012, 0.012, 0.012], "animation": 1},
            {"name": "b", "file": "models/Fox/)" +
               fox2 +
               R"(", "position": [0, 0, -1], "rotation": [0, 30, 0], "scale": [0.012, 0.012, 0.012], "animation": 2},
            {"name": "c", "file": "models/Fox/)" +
               fox3 +
               R"(", "position": [2.2, 0, 0.3], "rotation": [0, -100, 0], "scale": [0.012, 0.012, 0.012], "animation": 1},
            {"name": "d", "file": "models/BoxTextured/BoxTextured.gltf", "position": [-1, 0.5, 1.5], "scale": [0.6, 0.6, 0.6]},
            {"name": "e", "file": "models/BoxTextured/)" +
               box2 + R"(", "position": [1, 0.5, 1.5], "rotation": [0, 40, 0], "scale": [0.6, 0.6, 0.6]}]}}, )" +
               k_lighting;
    };
    const auto shared = render(scene("Fox.gltf", "Fox.gltf", "BoxTextured.gltf"), {}, 0.7);
    const auto copies = render(scene("Fox2.gltf", "Fox3.gltf", "BoxTextured2.gltf"), {}, 0.7);
    const auto one_pose =
        render(scene("Fox.gltf", "Fox.gltf", "BoxTextured.gltf"), {"models.model[b].animation=1"}, 0.7);
    ASSERT_EQ(shared.pixels.size(), copies.pixels.size());
    EXPECT_TRUE(shared.pixels == copies.pixels) << differing(shared, copies) << " pixels differ";
    EXPECT_GT(differing(shared, one_pose), 20u) << "the Fox playing the other animation shows its own pose";
}

TEST(ModelsGLTest, ARefusedFileFailsTheFrameNamingIt) {
    std::ofstream(work_dir() / "broken.gltf") << R"({"asset": {"version": "2.0"}, "nodes": [{"children": [0]}]})";
    for (const std::string &file :
         {std::string("missing.gltf"), std::string("broken.gltf"), std::string("../escape.gltf")}) {
        auto host = scene_host(k_models, {"models.model[box].file=" + file});
        LogCapture log;
        EXPECT_THROW(host->render_frame(0.0, 0), std::runtime_error) << file;
        EXPECT_TRUE(log.contains(file)) << log.all();
        EXPECT_TRUE(log.contains("model 'box'")) << log.all();
    }
    auto host = scene_host(k_models, {"models.model[fox].animation=7"});
    LogCapture log;
    EXPECT_THROW(host->render_frame(0.0, 0), std::runtime_error);
    EXPECT_TRUE(log.contains("animation 7 does not exist; models/Fox/Fox.gltf has 3")) << log.all();
    auto debug = scene_host(k_models, {"models.debug_material=no_roughness"});
    LogCapture debug_log;
    EXPECT_THROW(debug->render_frame(0.0, 0), std::runtime_error);
    EXPECT_TRUE(debug_log.contains("debug_material is 'no_roughness'; use no_normal_map, no_metallic"))
        << debug_log.all();
}

// Still models leave cached shadow maps alone; the walking Fox re-renders them every frame,
// and the resting Fox does not.
TEST(ModelsGLTest, OnlyTheWalkingFoxReRendersShadowMaps) {
    auto host = scene_host(k_models + ", " + k_lighting);
    uint64_t frame = 0;
    host->render_frame(0.0, frame++);
    for (int k = 1; k <= 3; ++k) {
        const auto st = host->render_frame(k / 30.0, frame++);
        ASSERT_NE(find(st, "lighting.shadow[sun]"), nullptr);
        EXPECT_FALSE(find(st, "lighting.shadow[sun]")->skipped) << "frame " << k << ": the fox walks";
    }
    host->apply_assignment("models.model[fox].animation=-1");
    host->render_frame(4 / 30.0, frame++);
    for (int k = 5; k <= 7; ++k) {
        const auto st = host->render_frame(k / 30.0, frame++);
        EXPECT_TRUE(find(st, "lighting.shadow[sun]")->skipped) << "frame " << k << ": nothing moves";
    }
}

// A .gltf with an external buffer and an external PNG (decoded by the host's image service), and
// a .glb (tinygltf's box01.glb), placed beside the scene: each draws.
TEST(ModelsGLTest, ExternalBuffersImagesAndGlbDraw) {
    const fs::path dir = work_dir() / "external";
    fs::create_directories(dir);
    std::vector<float> data = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0, 0, 1, 1, 1, 1, 0, 0, 0}; // 4 positions, 4 uvs
    std::vector<uint16_t> idx = {0, 1, 2, 0, 2, 3};
    std::ofstream bin(dir / "quad.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char *>(data.data()), std::streamsize(data.size() * 4));
    bin.write(reinterpret_cast<const char *>(idx.data()), std::streamsize(idx.size() * 2));
    bin.close();
    atl::image::Image red;
    red.width = red.height = 4;
    red.pixels.assign(4 * 4 * 4, 0.0f);
    for (size_t i = 0; i < red.pixels.size(); i += 4) red.pixels[i] = red.pixels[i + 3] = 1.0f;
    atl::image::write_image((dir / "red.png").string(), red);
    std::ofstream(dir / "quad.gltf")
        << R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "buffers": [{"byteLength": 92, "uri": "quad.bin"}],
      "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32}, {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                    {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],
      "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0}}], "textures": [{"source": 0}], "images": [{"uri": "red.png"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}]})";
    fs::copy_file(source_dir() / "tests/data/gltf/tinygltf/box01.glb", dir / "box01.glb",
                  fs::copy_options::overwrite_existing);
    const std::string none = R"("models": {})";
    const auto empty = render(none);
    const auto quad = render(
        R"("models": {"entities": {"model": [{"name": "quad", "file": "external/quad.gltf", "position": [0, 1, 2]}]}})");
    size_t red_pixels = 0;
    for (size_t i = 0; i < quad.pixels.size(); i += 4)
        red_pixels += quad.pixels[i] > 0.3f && quad.pixels[i + 1] < 0.1f && quad.pixels[i + 2] < 0.1f;
    EXPECT_GT(red_pixels, 200u) << "the quad shows its external red texture";
    const auto glb = render(
        R"("models": {"entities": {"model": [{"name": "glb", "file": "external/box01.glb", "position": [0, 1, 2]}]}})");
    EXPECT_GT(differing(empty, glb), 200u);
}

// CesiumMan as exporters write it, a .glb with its JPEG in the binary chunk, draws the same
// pixels as its .gltf copy with the JPEG as an external file: both go through the host's
// image service, from memory.
TEST(ModelsGLTest, EmbeddedJpegGlbDrawsLikeItsExternalCopy) {
    const fs::path samples = source_dir() / "tests/data/gltf/gltf-samples-2/CesiumMan";
    fs::copy(samples, work_dir() / "cesium", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    auto scene = [](const std::string &file) {
        return R"("models": {"entities": {"model": [{"name": "man", "file": "cesium/)" + file +
               R"(", "position": [0, 0, 2.5], "animation": -1}]}})";
    };
    const auto empty = render(R"("models": {})");
    const auto glb = render(scene("glTF-Binary/CesiumMan.glb"));
    const auto gltf = render(scene("glTF/CesiumMan.gltf"));
    EXPECT_GT(differing(empty, glb), 100u) << "CesiumMan is drawn";
    EXPECT_EQ(atl::image::compare_rgb(glb, gltf).max, 0.0f) << "the embedded JPEG decodes as the external one does";
    // The same file with its texture unreferenced (an unknown key is ignored): the JPEG shows.
    std::ifstream in(work_dir() / "cesium/glTF/CesiumMan.gltf");
    std::string text{std::istreambuf_iterator<char>(in), {}};
    text.replace(text.find("\"baseColorTexture\""), 18, "\"unusedTexture\"");
    std::ofstream(work_dir() / "cesium/glTF/untextured.gltf") << text;
    EXPECT_GT(differing(render(scene("glTF/untextured.gltf")), glb), 100u) << "the texture changes what is drawn";
}

namespace {
// A scene of its own: `file` (relative to work_dir()) alone under the default sun, seen from
// `eye` looking at `target`, width x height pixels; no ground, so every pixel is the model's or
// the clear colour.
struct View {
    glm::vec3 eye, target;
    float fov_y = 40.0f;
    uint32_t width = 320, height = 180;
    // The pixel that world point p lands on (rows top to bottom).
    glm::ivec2 pixel(const glm::vec3 &p) const {
        const glm::mat4 vp = glm::perspective(glm::radians(fov_y), float(width) / float(height), 0.1f, 100.0f) *
                             glm::lookAt(eye, target, glm::vec3(0, 1, 0));
        const glm::vec4 c = vp * glm::vec4(p, 1.0f);
        const glm::vec2 ndc = glm::vec2(c) / c.w;
        return {int((ndc.x * 0.5f + 0.5f) * float(width)), int((0.5f - ndc.y * 0.5f) * float(height))};
    }
};
// The models plugin's largest and mean per-channel difference (of 255) a quantized copy may
// draw at against its original. Measured 0 and 0: the box's positions (+-0.5), normals (+-1) and uvs
// (multiples of 1/4096) are exact in the quantized types, so only a decoding error shows.
constexpr float k_quantized_max = 2.0f;
constexpr double k_quantized_mean = 0.05;
// A Draco copy's uvs move by up to half a 14-bit step (6 / 16383 / 2 over the box's uv range of
// 6), which puts a few pixels on the other side of a texel edge: measured mean 0.0097/255 and 25
// of 57,600 pixels differing (by up to 111/255); with 8-bit uvs 0.50/255 and 847 pixels.
constexpr double k_draco_mean = 0.05;
constexpr size_t k_draco_pixels = 100;
// A meshopt copy decodes losslessly but for its filters' rounding (16-bit octahedral normals):
// measured max 0.12/255, mean 0.00001/255.
constexpr float k_meshopt_max = 2.0f;
constexpr double k_meshopt_mean = 0.05;
// A vector as scene JSON: [x, y, z].
std::string json_vec(const glm::vec3 &a) {
    return "[" + std::to_string(a.x) + ", " + std::to_string(a.y) + ", " + std::to_string(a.z) + "]";
}
// `empty`: the scene without its model, for what the model covers.
atl::image::Image render_alone(const std::string &file, const View &v, const std::string &extra = "", double time = 0.0,
                               bool empty = false) {
    const fs::path p = work_dir() / "alone.json";
    const auto vec = json_vec;
    std::ofstream(p) << R"({"atoll_scene": 1, "output": {"width": )" << v.width << R"(, "height": )" << v.height
                     << R"(},
      "camera": {"position": )"
                     << vec(v.eye) << R"(, "target": )" << vec(v.target) << R"(, "fov_y_degrees": )" << v.fov_y
                     << R"(, "near": 0.1, "far": 100},
      "plugins": {"org.atoll.test.clear": {}, "models": {"entities": {"model": [)"
                     << (empty ? "" : R"({"name": "m", "file": ")" + file + "\"" + extra + "}") << "]}}}}";
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir(), test_plugin_dir()}));
    host->apply_scene(atl::scene::load_scene_file(p.string()));
    host->render_frame(time, 0);
    return host->read_resource("scene.color");
}
glm::vec3 rgb_at(const atl::image::Image &im, glm::ivec2 px) {
    const float *p =
        im.at(uint32_t(std::clamp(px.x, 0, int(im.width) - 1)), uint32_t(std::clamp(px.y, 0, int(im.height) - 1)));
    return {p[0], p[1], p[2]};
}
// Hue classes robust to the sun's shading: each channel above or below half the brightest.
std::string colour_name(const glm::vec3 &c) {
    const float top = std::max({c.r, c.g, c.b});
    if (top < 0.05f) return "black";
    const bool r = c.r > 0.5f * top, g = c.g > 0.5f * top, b = c.b > 0.5f * top;
    return r && g && b ? "white"
           : r && g    ? "yellow"
           : r && b    ? "magenta"
           : g && b    ? "cyan"
           : r         ? "red"
           : g         ? "green"
                       : "blue";
}
} // namespace

// The texture transform file of plugins/models/tests/data (see make_texture_transform.py for
// what each quad must show): two points of each quad, uv (0.25, 0.25) and (0.75, 0.75), have
// the colour the spec's formula gives. Each of these fails it: the transform ignored (quads 0
// and 1 show red/white and green), the rotation's sign flipped (quad 1 green), texCoord's
// override ignored (quad 2 red/white), COLOR_0 ignored (quad 3 white).
TEST(ModelsGLTest, TextureTransformAndVertexColoursGiveTheSpecsTexels) {
    fs::copy_file(source_dir() / "plugins/models/tests/data/texture_transform.gltf",
                  work_dir() / "texture_transform.gltf", fs::copy_options::overwrite_existing);
    const View v{{0, 0.8f, 7.0f}, {0, 0.8f, 0}};
    const auto im = render_alone("texture_transform.gltf", v);
    const char *expected[] = {"white", "red", "blue", "magenta"};
    for (int q = 0; q < 4; ++q)
        for (const glm::vec2 uv : {glm::vec2(0.25f), glm::vec2(0.75f)}) {
            // uv (0, 0) is the quad's top left corner: x -0.8, y 1.6 about its centre.
            const glm::vec3 p(-3.0f + 2.0f * float(q) - 0.8f + 1.6f * uv.x, 1.6f - 1.6f * uv.y, 0.0f);
            const glm::vec3 c = rgb_at(im, v.pixel(p));
            EXPECT_EQ(colour_name(c), expected[q])
                << "quad " << q << " at uv " << uv.x << "," << uv.y << ": " << c.r << " " << c.g << " " << c.b;
        }
}

// TextureSettingsTest (tests/data/gltf/gltf-samples-2): every test row shows its green check
// mark or green bar and none of the red crosses a wrong wrap mode or an ignored doubleSided shows.
// The crosses are the only red in the file, so the test counts red pixels over the whole wall
// and checks that the green ones are there; each of these fails it: REPEAT for every sampler
// (the clamp rows cross), back faces drawn for single-sided materials (the single-sided row
// crosses), culling of double-sided ones (the double-sided row crosses).
TEST(ModelsGLTest, TextureSettingsTestShowsNoFailureCrosses) {
    fs::copy(source_dir() / "tests/data/gltf/gltf-samples-2/TextureSettingsTest", work_dir() / "texture_settings",
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    const View v{{0, -0.5f, 15.0f}, {0, -0.5f, 0}, 45.0f, 400, 400};
    const auto im = render_alone("texture_settings/glTF/TextureSettingsTest.gltf", v);
    atl::image::write_image((work_dir() / "texture_settings.png").string(), im);
    size_t red = 0, green = 0;
    for (uint32_t y = 0; y < im.height; ++y)
        for (uint32_t x = 0; x < im.width; ++x) {
            const std::string c = colour_name(rgb_at(im, {int(x), int(y)}));
            red += c == "red", green += c == "green";
        }
    EXPECT_EQ(red, 0u) << "failure crosses show: see " << (work_dir() / "texture_settings.png");
    EXPECT_GT(green, 2000u) << "the check marks are missing: see " << (work_dir() / "texture_settings.png");
}

// AnimatedMorphCube: its weights animation changes what is drawn (the morphed vertices are
// re-uploaded per pose); resting, two times look alike.
TEST(ModelsGLTest, MorphTargetsAnimateInTheFrame) {
    fs::copy(source_dir() / "tests/data/gltf/gltf-samples-2/AnimatedMorphCube", work_dir() / "morph",
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    const View v{{0, 1.5f, 5.0f}, {0, 0.5f, 0}};
    auto at = [&](double t, int animation) {
        return render_alone("morph/glTF/AnimatedMorphCube.gltf", v,
                            R"(, "position": [0, 0.5, 0], "animation": )" + std::to_string(animation), t);
    };
    EXPECT_GT(differing(at(0.0, 0), at(1.0, 0)), 100u) << "the morph plays";
    EXPECT_EQ(differing(at(0.0, -1), at(1.0, -1)), 0u) << "resting";
}

// alphaMode BLEND (tests/data/blend.gltf, see make_blend.py): two translucent quads over an
// opaque one blend back to front after the opaque scene, whatever their order in the file.
// Fails with blending off (pure blue), with file order (green over blue), or with the blended
// ones drawn before the opaque red (no red under them).
TEST(ModelsGLTest, BlendedPrimitivesBlendBackToFrontOverTheOpaqueScene) {
    fs::copy_file(source_dir() / "plugins/models/tests/data/blend.gltf", work_dir() / "blend.gltf",
                  fs::copy_options::overwrite_existing);
    const View v{{1.5f, 0.8f, 8.0f}, {1.5f, 0.8f, 0}};
    const auto im = render_alone("blend.gltf", v);
    const glm::vec3 light = rgb_at(im, v.pixel({3, 0.8f, 0}));
    const glm::vec3 stack = rgb_at(im, v.pixel({0, 0.8f, 1}));
    const glm::vec3 want = light * glm::vec3(0.25f, 0.25f, 0.5f);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(stack[c], want[c], 0.01f) << "channel " << c << " (light " << light[c] << ")";
}

// KHR_mesh_quantization: BoxTextured_quantized.gltf (tests/data/make_quantized.py: normalized
// SHORT positions under a dequantizing node scale, normalized BYTE normals, unnormalized
// UNSIGNED_SHORT uvs under a KHR_texture_transform scale) draws within the tolerance below of
// BoxTextured itself. Read as unnormalized or without the node scale, it is off by the box.
TEST(ModelsGLTest, QuantizedCopyDrawsLikeTheOriginal) {
    fs::copy_file(source_dir() / "plugins/models/tests/data/BoxTextured_quantized.gltf",
                  work_dir() / "BoxTextured_quantized.gltf", fs::copy_options::overwrite_existing);
    const View v{{1.5f, 1.8f, 3.0f}, {0, 0, 0}};
    const auto original = render_alone("models/BoxTextured/BoxTextured.gltf", v);
    const auto quantized = render_alone("BoxTextured_quantized.gltf", v);
    const auto d = atl::image::compare_rgb(original, quantized);
    EXPECT_LE(d.max * 255.0f, k_quantized_max) << "max " << d.max * 255.0f << "/255";
    EXPECT_LE(d.mean * 255.0, k_quantized_mean) << "mean " << d.mean * 255.0 << "/255";
    EXPECT_GT(differing(render_alone("none.gltf", v, "", 0.0, true), original), 5000u)
        << "the box covers much of the frame";
}

// The Draco copy (tests/data/make_draco.py: 14-bit positions and uvs, 10-bit normals) draws
// like BoxTextured within k_draco_mean and k_draco_pixels; fails with the copy's uvs quantized
// to 8 bits (-qt 8).
TEST(ModelsGLTest, DracoCopyDrawsLikeTheOriginal) {
    fs::copy_file(source_dir() / "plugins/models/tests/data/BoxTextured_draco.gltf",
                  work_dir() / "BoxTextured_draco.gltf", fs::copy_options::overwrite_existing);
    const View v{{1.5f, 1.8f, 3.0f}, {0, 0, 0}};
    const auto original = render_alone("models/BoxTextured/BoxTextured.gltf", v);
    const auto draco = render_alone("BoxTextured_draco.gltf", v);
    const auto d = atl::image::compare_rgb(original, draco);
    EXPECT_LE(d.mean * 255.0, k_draco_mean) << "mean " << d.mean * 255.0 << "/255";
    EXPECT_LE(differing(original, draco), k_draco_pixels);
    EXPECT_GT(differing(render_alone("none.gltf", v, "", 0.0, true), original), 5000u)
        << "the box covers much of the frame";
}

// The meshopt copy (tests/data/make_meshopt.cpp) draws like BoxTextured within
// k_meshopt_max and k_meshopt_mean; fails with the OCTAHEDRAL filter not applied to its
// normals (measured max 116/255, mean 4.8/255).
TEST(ModelsGLTest, MeshoptCopyDrawsLikeTheOriginal) {
    fs::copy_file(source_dir() / "plugins/models/tests/data/BoxTextured_meshopt.gltf",
                  work_dir() / "BoxTextured_meshopt.gltf", fs::copy_options::overwrite_existing);
    const View v{{1.5f, 1.8f, 3.0f}, {0, 0, 0}};
    const auto original = render_alone("models/BoxTextured/BoxTextured.gltf", v);
    const auto meshopt = render_alone("BoxTextured_meshopt.gltf", v);
    const auto d = atl::image::compare_rgb(original, meshopt);
    EXPECT_LE(d.max * 255.0f, k_meshopt_max) << "max " << d.max * 255.0f << "/255";
    EXPECT_LE(d.mean * 255.0, k_meshopt_mean) << "mean " << d.mean * 255.0 << "/255";
}

namespace {
// The physically based goldens: one model from tests/data/gltf (copied beside the scene) under
// a sun and a fill light of the lighting plugin, no shadows, seen from `v`; `assignments` as in
// render().
// Behind the model: the clear test plugin (a flat colour, no environment), or "sky" (the
// gradient, and its environment lighting the BRDF).
atl::image::Image render_pbr(const std::string &file, const View &v, const std::vector<std::string> &assignments = {},
                             const std::string &background = "org.atoll.test.clear") {
    const fs::path dir = work_dir() / "pbr";
    fs::create_directories(dir);
    for (const char *f :
         {"gltf-samples-2/NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb", "spheres/spheres.gltf"})
        fs::copy_file(source_dir() / "tests/data/gltf" / f, dir / fs::path(f).filename(),
                      fs::copy_options::overwrite_existing);
    const auto vec = json_vec;
    const fs::path p = dir / "scene.json";
    std::ofstream(p) << R"({"atoll_scene": 1, "output": {"width": )" << v.width << R"(, "height": )" << v.height
                     << R"(}, "camera": {"position": )" << vec(v.eye) << R"(, "target": )" << vec(v.target)
                     << R"(, "fov_y_degrees": )" << v.fov_y << R"(, "near": 0.1, "far": 100},
      "plugins": {")" << background
                     << R"(": {}, "lighting": {"params": {"ambient_color": [0.16, 0.19, 0.24]},
        "entities": {"directional_light": [
          {"name": "sun", "direction": [-0.35, -0.45, -0.82], "color": [1.0, 0.95, 0.88], "intensity": 1.0, "shadows": false},
          {"name": "fill", "direction": [0.6, -0.2, -0.8], "color": [0.45, 0.5, 0.65], "intensity": 0.35, "shadows": false}]}},
      "models": {"entities": {"model": [{"name": "m", "file": ")"
                     << fs::path(file).filename().string() << "\"}]}}}}";
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir(), test_plugin_dir()}));
    host->apply_scene(atl::scene::load_scene_file(p.string()));
    for (const auto &a : assignments) {
        if (a[0] == '+' || a[0] == '-') host->apply_entity_command(a.substr(1), a[0] == '+');
        else host->apply_assignment(a);
    }
    host->render_frame(0.0, 0);
    return host->read_resource("scene.color");
}
const View k_mirror_view{{0.0f, -0.08f, 3.4f}, {0.0f, -0.08f, 0.0f}, 45.0f, 240, 192};
const View k_spheres_view{{0.6f, 0.0f, 8.6f}, {0.6f, 0.0f, 0.0f}, 40.0f, 256, 160};
const fs::path k_mirror_golden = source_dir() / "plugins/models/tests/golden/pbr_mirror.png";
const fs::path k_spheres_golden = source_dir() / "plugins/models/tests/golden/pbr_spheres.png";
const fs::path k_sky_spheres_golden = source_dir() / "plugins/models/tests/golden/pbr_spheres_sky.png";
// As the samples' golden: bit-exact run to run on llvmpipe, below the smallest mutation.
constexpr float k_pbr_max = 10.0f;
constexpr double k_pbr_mean = 0.1;
// Generated against supplied tangents, mean of 255 (measured max 1.7/255, mean 0.000/255).
constexpr double k_generated_mean = 2.0;
// `file` matches `golden` (or rewrites it with ATOLL_UPDATE_GOLDENS=1), and each of
// `mutations` (an assignment) fails it.
void expect_pbr_golden(const std::string &file, const View &v, const fs::path &golden,
                       const std::vector<std::string> &mutations,
                       const std::string &background = "org.atoll.test.clear") {
    const auto r = compare_golden(render_pbr(file, v, {}, background), golden, k_pbr_max, k_pbr_mean);
    std::printf("%s\n", r.message.c_str());
    EXPECT_TRUE(r.pass) << r.message;
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) return;
    for (const auto &m : mutations) {
        const auto bad = compare_golden(render_pbr(file, v, {m}, background), golden, k_pbr_max, k_pbr_mean, true);
        std::printf("mutation %s: %s\n", m.c_str(), bad.message.c_str());
        EXPECT_FALSE(bad.pass) << m << " still matches the golden: " << bad.message;
    }
}
} // namespace

// NormalTangentMirrorTest: the normal map in the supplied tangent frames over mirrored UVs,
// metallic-roughness and occlusion from one map, shaded by the BRDF. Mutations that must each
// fail the golden (measured max / mean of 255 on llvmpipe):
//   models.debug_material=no_normal_map   (the flat panel)                       183 / 1.27
//   models.debug_material=flip_tangents   (every bitangent turned over)          185 / 1.31
//   models.debug_material=no_metallic     (metallic forced to 0)                 152 / 20.4
//   models.brdf=false                     (Blinn-Phong on the base colour)       155 / 24.8
TEST(ModelsGLTest, NormalTangentMirrorMatchesGolden) {
    expect_pbr_golden("gltf-samples-2/NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb", k_mirror_view,
                      k_mirror_golden,
                      {"models.debug_material=no_normal_map", "models.debug_material=flip_tangents",
                       "models.debug_material=no_metallic", "models.brdf=false"});
}

// The metal/rough grid (tests/data/gltf/spheres/make_spheres.py): metallic 0..1 across,
// roughness 0.1..1 down, one emissive sphere. Mutations that must each fail the golden
// (measured max / mean of 255 on llvmpipe):
//   models.debug_material=no_metallic     (every sphere a dielectric)            148 / 6.5
//   models.debug_material=no_emissive     (the emissive sphere dark)             225 / 1.8
//   models.brdf=false                     (Blinn-Phong on the base colour)       233 / 8.4
// (The normal-map mutations change nothing here: the spheres have no normal map.)
TEST(ModelsGLTest, MetalRoughSpheresMatchGolden) {
    expect_pbr_golden("spheres/spheres.gltf", k_spheres_view, k_spheres_golden,
                      {"models.debug_material=no_metallic", "models.debug_material=no_emissive", "models.brdf=false"});
}

// The same grid under the sky, whose environment (irradiance and prefiltered specular light)
// replaces the uniform ambient colour: the metals reflect the gradient. Mutations that must each
// fail the golden (measured max / mean of 255 on llvmpipe):
//   sky.environment=false                 (the uniform ambient colour instead)   106 / 6.07
//   models.debug_material=no_metallic     (every sphere a dielectric)            154 / 4.51
//   models.brdf=false                     (Blinn-Phong, which ignores it)        233 / 6.20
TEST(ModelsGLTest, MetalRoughSpheresUnderTheSkyMatchGolden) {
    expect_pbr_golden("spheres/spheres.gltf", k_spheres_view, k_sky_spheres_golden,
                      {"sky.environment=false", "models.debug_material=no_metallic", "models.brdf=false"}, "sky");
}

// Tangents generated from the UVs (the file's TANGENT renamed to an application-specific
// "_ANGENT", which the loader ignores) shade NormalTangentMirrorTest's mirrored halves as its
// supplied MikkTSpace tangents do, within the difference the methods' weighting makes; flipped
// generated tangents do not.
TEST(ModelsGLTest, GeneratedTangentsShadeLikeSuppliedOnes) {
    const fs::path dir = work_dir() / "pbr";
    const std::string file = "gltf-samples-2/NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb";
    const auto supplied = render_pbr(file, k_mirror_view);
    std::ifstream in(dir / "NormalTangentMirrorTest.glb", std::ios::binary);
    std::string bytes{std::istreambuf_iterator<char>(in), {}};
    const size_t at = bytes.find("\"TANGENT\"");
    ASSERT_NE(at, std::string::npos);
    bytes.replace(at, 9, "\"_ANGENT\"");
    std::ofstream(dir / "generated.glb", std::ios::binary) << bytes;
    const auto generated = render_pbr("generated.glb", k_mirror_view);
    const auto flipped = render_pbr("generated.glb", k_mirror_view, {"models.debug_material=flip_tangents"});
    const auto same = atl::image::compare_rgb(generated, supplied), worse = atl::image::compare_rgb(flipped, supplied);
    std::printf("generated against supplied tangents: max %.1f mean %.3f of 255; flipped: max %.1f mean %.3f\n",
                same.max * 255.0, same.mean * 255.0, worse.max * 255.0, worse.mean * 255.0);
    EXPECT_LT(same.mean * 255.0, k_generated_mean);
    EXPECT_GT(worse.mean * 255.0, 1.0) << "flipped generated tangents (measured mean 3.8/255) show";
}

// The BRDF under every light kind of the lighting contract: a ranged point light (clustered) and
// a shadow-casting spot light in front of the spheres each light them (many pixels change), the
// frame stays finite, and the BRDF shades them otherwise than Blinn-Phong does.
TEST(ModelsGLTest, BrdfLightsEveryLightKind) {
    const std::string file = "spheres/spheres.gltf";
    const auto base = render_pbr(file, k_spheres_view);
    const std::vector<std::string> point = {"+lighting.point_light[p]", "lighting.point_light[p].position=-1,1,2",
                                            "lighting.point_light[p].range=6", "lighting.point_light[p].intensity=3",
                                            "lighting.clustering=on"};
    const std::vector<std::string> spot = {"+lighting.spot_light[s]", "lighting.spot_light[s].position=1,-1,4",
                                           "lighting.spot_light[s].direction=0,0,-1",
                                           "lighting.spot_light[s].intensity=3", "lighting.spot_light[s].shadows=true"};
    for (const auto &light : {point, spot}) {
        const auto lit = render_pbr(file, k_spheres_view, light);
        for (float v : lit.pixels) ASSERT_TRUE(std::isfinite(v)) << light[0];
        EXPECT_GT(differing(base, lit), 1000u) << light[0] << " lights the spheres";
        auto phong = light;
        phong.push_back("models.brdf=false");
        EXPECT_GT(differing(lit, render_pbr(file, k_spheres_view, phong)), 1000u) << light[0];
    }
}
