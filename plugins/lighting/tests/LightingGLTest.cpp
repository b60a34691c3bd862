// The lighting plugin in a test host: CPU-vs-llvmpipe agreement of the shared lighting GLSL
// (through the std430 light struct), scenes/lighting.json with visible shadows and a golden
// image, cached shadow maps, no shadow passes without casters, and the stability cases.
#include "gl_test_support.hpp"

#include "gl/shader_program.hpp"
#include "image/image.hpp"
#include "metrics/image_metrics.hpp"
#include "metrics/stress_run.hpp"
#include "atoll/lighting.hpp"
#include "scene/scene_file.hpp"

#include <glad/gl.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>

using namespace atl::test;
using namespace atl::glsl;
namespace fs = std::filesystem;

namespace {

// scenes/lighting.json, smaller and coarser so the test runs in seconds on llvmpipe.
std::unique_ptr<atl::host::Engine> scene_host(std::vector<std::string> assignments = {}) {
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir()}));
    host->apply_scene(atl::scene::load_scene_file((source_dir() / "scenes/lighting.json").string()));
    host->settings().width = 320;
    host->settings().height = 180;
    for (const char *a : {"terrain.mesh_resolution=129", "lighting.shadow_map_size=1024"}) host->apply_assignment(a);
    for (const auto &a : assignments) host->apply_assignment(a);
    return host;
}

atl::image::Image render(atl::host::Engine &host, uint64_t frame = 0) {
    host.render_frame(double(frame) / 60.0, frame);
    return host.read_resource("scene.color");
}

size_t bad_pixels(const atl::image::Image &im) {
    size_t n = 0;
    for (float v : im.pixels) n += !std::isfinite(v);
    return n;
}

// Light k of `count` on a golden-angle spiral over the island, 4 units up (as
// plugins/lighting/bench/light_count.py places them), as an assignment's value.
std::string spiral(int k, int count) {
    const float a = 2.39996323f * float(k), r = 30.0f * std::sqrt((float(k) + 0.5f) / float(count));
    return std::to_string(r * std::cos(a)) + ",4," + std::to_string(r * std::sin(a));
}

const atl::host::PassTiming *find(const atl::host::FrameStats &s, const std::string &name) {
    for (const auto &p : s.passes)
        if (p.name == name) return &p;
    return nullptr;
}

struct Sample {
    vec4 position, normal, view; // position.w: distance for attenuation; normal.w shininess; view.w shadow
};

} // namespace

namespace {
// Acne on scenes/lighting_acne.json (lone convex spheres under a 7-degree sun: nothing can truly
// shadow their lit side). Lit pixels: where the sun adds light with its shadows off. Acne: a lit
// pixel whose shadow lookup removes more than 10% of the sun's light. Returns the acne fraction.
struct Acne {
    std::unique_ptr<atl::host::Engine> host;
    atl::image::Image reference, dark;
    explicit Acne(uint32_t w, uint32_t h) {
        host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir()}));
        host->apply_scene(atl::scene::load_scene_file((source_dir() / "scenes/lighting_acne.json").string()));
        host->settings().width = w, host->settings().height = h;
        host->apply_assignment("lighting.directional_light[sun].shadows=false");
        reference = render(*host);
        host->apply_assignment("lighting.directional_light[sun].intensity=0");
        dark = render(*host);
        host->apply_assignment("lighting.directional_light[sun].intensity=1");
        host->apply_assignment("lighting.directional_light[sun].shadows=true");
    }
    double rate(const std::string &bias, const std::string &slope, const std::string &offset, uint64_t frame) {
        host->apply_assignment("lighting.constant_bias=" + bias);
        host->apply_assignment("lighting.slope_bias=" + slope);
        host->apply_assignment("lighting.normal_offset=" + offset);
        const auto im = render(*host, frame);
        size_t lit = 0, acne = 0;
        for (size_t i = 0; i < im.pixels.size(); i += 4) {
            auto sum = [&](const atl::image::Image &x) { return x.pixels[i] + x.pixels[i + 1] + x.pixels[i + 2]; };
            const float sun = sum(reference) - sum(dark);
            if (!(sun > 0.01f)) continue;
            ++lit;
            acne += sum(reference) - sum(im) > 0.1f * sun;
        }
        return double(acne) / double(std::max<size_t>(lit, 1));
    }
};
} // namespace

// Without any bias a grazing sun speckles the spheres' lit side (so the scene does provoke
// acne); the default biases remove it.
TEST(LightingGLTest, GrazingLightAcneNeedsTheBiases) {
    Acne acne(320, 180);
    const double none = acne.rate("0", "0", "0", 1), defaults = acne.rate("0.02", "1.5", "0.05", 2);
    std::printf("acne: no bias %.2f%%, default biases %.2f%%\n", 100 * none, 100 * defaults);
    EXPECT_GT(none, 0.05);
    EXPECT_LT(defaults, 0.005);
}

TEST(LightingGLTest, CpuAndLlvmpipeAgree) {
    std::string log;
    const GLuint program =
        atl::gl::build_program({{ATOLL_STAGE_COMPUTE, source_dir() / "plugins/lighting/tests/agreement.comp", ""}},
                               {source_dir() / "shaders"}, log);
    ASSERT_NE(program, 0u) << log;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    auto rv = [&](float s) { return vec3(u(rng), u(rng), u(rng)) * s; };
    std::vector<AtollLight> lights;
    for (int k = 0; k < 24; ++k) {
        AtollLight l{};
        l.position_type = vec4(rv(10.0f), float(k % 3));
        l.direction_range = vec4(k % 7 == 0 ? vec3(0.0f) : rv(1.0f), 0.0f); // some zero directions
        l.color_intensity = vec4(abs(rv(1.0f)), 2.0f);
        l.attenuation = k % 5 == 0 ? vec4(0.0f) : vec4(0.5f, 0.125f, 0.01f * float(k), 0.3f);
        const float inner = k % 4 == 0 ? 0.0f : (k % 4 == 1 ? 3.14159265f : 0.3f);
        l.cone_shadow = vec4(std::cos(inner), std::cos(k % 4 == 2 ? 0.6f : inner), -1.0f, 0.0f);
        l.shadow_params = vec4(0.001f, 0.05f, 1.0f, 0.25f);
        l.shadow_matrix = mat4(vec4(rv(1.0f), 0.0f), vec4(rv(1.0f), 0.0f), vec4(rv(1.0f), 0.0f), vec4(rv(3.0f), 1.0f));
        lights.push_back(l);
    }
    const float shininess[] = {0.0f, 1.0f, 32.0f, 1e4f};
    std::vector<Sample> samples;
    for (int i = 0; i < 4096; ++i) {
        Sample s;
        s.position = vec4(rv(10.0f), i % 9 == 0 ? 0.0f : std::abs(u(rng)) * 20.0f);
        if (i % 31 == 0) s.position = lights[size_t(i) % lights.size()].position_type; // light on the surface
        s.position.w = std::abs(s.position.w);
        s.normal = vec4(i % 13 == 0 ? vec3(0.0f) : rv(1.0f), shininess[i % 4]);
        s.view = vec4(i % 17 == 0 ? vec3(0.0f) : rv(5.0f), float(i % 3) * 0.5f);
        samples.push_back(s);
    }
    // shininess also rides in the light (cone_shadow.w) for light_contribution
    GLuint buffers[3];
    glCreateBuffers(3, buffers);
    glNamedBufferStorage(buffers[0], GLsizeiptr(lights.size() * sizeof(AtollLight)), lights.data(), 0);
    glNamedBufferStorage(buffers[1], GLsizeiptr(samples.size() * sizeof(Sample)), samples.data(), 0);
    glNamedBufferStorage(buffers[2], GLsizeiptr(samples.size() * 3 * sizeof(vec4)), nullptr, 0);
    for (GLuint k = 0; k < 3; ++k) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, k, buffers[k]);
    glProgramUniform1ui(program, glGetUniformLocation(program, "u_count"), GLuint(samples.size()));
    glProgramUniform1ui(program, glGetUniformLocation(program, "u_lights"), GLuint(lights.size()));
    glUseProgram(program);
    glDispatchCompute(GLuint(samples.size() + 63) / 64, 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<vec4> gpu(samples.size() * 3);
    glGetNamedBufferSubData(buffers[2], 0, GLsizeiptr(gpu.size() * sizeof(vec4)), gpu.data());
    glUseProgram(0);
    glDeleteBuffers(3, buffers);
    glDeleteProgram(program);

    // Relative tolerance: llvmpipe's pow is exp2(y log2 x), so power 1e4 amplifies the last bit of
    // n.h by 1e4; everything else agrees to float rounding.
    double worst = 0;
    auto near = [&](float g, float c, float tol, const char *what, size_t i) {
        const double e = std::abs(double(g) - double(c)) / std::max(1.0, std::abs(double(c)));
        worst = std::max(worst, e);
        EXPECT_LE(e, tol) << what << " sample " << i << ": gpu " << g << " cpu " << c;
    };
    for (size_t i = 0; i < samples.size(); ++i) {
        const auto &s = samples[i];
        const AtollLight &l = lights[i % lights.size()];
        const vec3 c =
            light_contribution(l, vec3(s.position), vec3(s.normal), vec3(s.view), vec3(0.7f, 0.5f, 0.3f), s.view.w);
        const vec4 m = l.shadow_matrix * vec4(vec3(s.position), 1.0f);
        const vec2 bp = blinn_phong(vec3(s.normal), vec3(light_vector(l, vec3(s.position))), vec3(s.view), s.normal.w);
        const float sp = spot_factor(vec3(s.position) - vec3(l.position_type), vec3(l.direction_range), l.cone_shadow.x,
                                     l.cone_shadow.y);
        const float tol = s.normal.w > 100.0f ? 5e-3f : 1e-4f;
        for (int k = 0; k < 3; ++k) near(gpu[3 * i][k], c[k], 1e-4f, "contribution", i);
        near(gpu[3 * i].w, light_attenuation(s.position.w, vec3(l.attenuation)), 1e-5f, "attenuation", i);
        for (int k = 0; k < 4; ++k) near(gpu[3 * i + 1][k], m[k], 1e-5f, "shadow matrix (std430 layout)", i);
        near(gpu[3 * i + 2].x, bp.x, 1e-5f, "diffuse", i);
        near(gpu[3 * i + 2].y, bp.y, tol, "specular", i);
        near(gpu[3 * i + 2].z, sp, 1e-4f, "spot", i);
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(gpu[3 * i][k])) << i;
    }
    RecordProperty("worst_relative_error", std::to_string(worst));
    std::printf("CPU vs llvmpipe: worst relative error %.3g over %zu samples\n", worst, samples.size());
}

// The shader's PCF takes (r+1)^2 compare gathers with per-texel weights instead of (2r+1)^2
// bilinear compare taps; this holds it to the tap loop, computed here from the texels, for
// every radius, on two maps with different contents (a swapped gather component or a wrong
// weight shows as a difference far above rounding).
TEST(LightingGLTest, GatherPcfEqualsBilinearTapLoop) {
    std::string log;
    const GLuint program = atl::gl::build_program(
        {{ATOLL_STAGE_COMPUTE, source_dir() / "plugins/lighting/tests/pcf.comp", ""}}, {source_dir() / "shaders"}, log);
    ASSERT_NE(program, 0u) << log;
    constexpr int n = 64; // map size
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> depth[2];
    GLuint tex; // both maps as layers of one array, as the lighting plugin's "shadow.maps"
    glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &tex);
    glTextureStorage3D(tex, 1, GL_DEPTH_COMPONENT32F, n, n, 2);
    for (int m = 0; m < 2; ++m) {
        depth[m].resize(n * n);
        for (int k = 0; k < n * n; ++k) depth[m][size_t(k)] = m == 0 ? u(rng) : 0.3f + 0.4f * float((k % n) / 4 % 2);
        glTextureSubImage3D(tex, 0, 0, 0, m, n, n, 1, GL_DEPTH_COMPONENT, GL_FLOAT, depth[m].data());
    }
    GLuint sampler;
    glCreateSamplers(1, &sampler);
    glSamplerParameteri(sampler, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glSamplerParameteri(sampler, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glSamplerParameteri(sampler, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(sampler, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(sampler, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glSamplerParameteri(sampler, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glBindTextureUnit(atl::lighting::k_shadow_unit, tex);
    glBindSampler(atl::lighting::k_shadow_unit, sampler);
    // CPU: the average of bilinear compare taps one texel apart (what GL_LINEAR + compare does).
    auto texel = [&](int m, int x, int y) {
        x = std::clamp(x, 0, n - 1), y = std::clamp(y, 0, n - 1);
        return depth[m][size_t(y * n + x)];
    };
    auto taps = [&](int m, vec3 c, int r) {
        double sum = 0;
        for (int y = -r; y <= r; ++y)
            for (int x = -r; x <= r; ++x) {
                const float h = 0.5f / n;
                const vec2 uv = clamp(vec2(c) + vec2(float(x), float(y)) / float(n), vec2(h), vec2(1.0f - h));
                const vec2 t = uv * float(n) - 0.5f, i0 = floor(t), f = t - i0;
                auto lit = [&](int dx, int dy) { return c.z <= texel(m, int(i0.x) + dx, int(i0.y) + dy) ? 1.0 : 0.0; };
                sum += (lit(0, 0) * (1 - f.x) + lit(1, 0) * f.x) * (1 - f.y) +
                       (lit(0, 1) * (1 - f.x) + lit(1, 1) * f.x) * f.y;
            }
        return sum / double((2 * r + 1) * (2 * r + 1));
    };
    for (int r = 0; r <= 3; ++r) {
        SCOPED_TRACE("pcf radius " + std::to_string(r));
        // Two directional lights whose shadow matrix is the identity: world xy = uv, z = depth.
        std::vector<unsigned char> buffer(atl::lighting::Header::bytes_for(2), 0);
        for (int m = 0; m < 2; ++m) {
            AtollLight l{};
            l.position_type = vec4(0.0f, 0.0f, 0.0f, ATOLL_LIGHT_DIRECTIONAL);
            l.direction_range = vec4(0.0f, -1.0f, 0.0f, 0.0f);
            l.cone_shadow = vec4(-1.0f, -1.0f, float(m), 0.0f);
            l.shadow_params = vec4(0.0f, 0.0f, float(r), 1.0f);
            l.shadow_matrix = mat4(1.0f);
            std::memcpy(buffer.data() + sizeof(atl::lighting::Header) + size_t(m) * sizeof l, &l, sizeof l);
        }
        std::vector<vec4> points;
        const float margin = (float(r) + 1.5f) / n; // away from the border clamp, which differs by design
        std::uniform_real_distribution<float> p(margin, 1.0f - margin);
        for (int i = 0; i < 512; ++i) points.push_back(vec4(p(rng), p(rng), u(rng), 0.0f));
        GLuint buffers[3];
        glCreateBuffers(3, buffers);
        glNamedBufferStorage(buffers[0], GLsizeiptr(points.size() * sizeof(vec4)), points.data(), 0);
        glNamedBufferStorage(buffers[1], GLsizeiptr(points.size() * sizeof(vec4)), nullptr, 0);
        glNamedBufferStorage(buffers[2], GLsizeiptr(buffer.size()), buffer.data(), 0);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buffers[0]);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, buffers[1]);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, atl::lighting::k_binding, buffers[2]);
        glProgramUniform1ui(program, glGetUniformLocation(program, "u_count"), GLuint(points.size()));
        glUseProgram(program);
        glDispatchCompute(GLuint(points.size() + 63) / 64, 1, 1);
        glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
        std::vector<vec4> gpu(points.size());
        glGetNamedBufferSubData(buffers[1], 0, GLsizeiptr(gpu.size() * sizeof(vec4)), gpu.data());
        glUseProgram(0);
        glDeleteBuffers(3, buffers);
        double worst = 0, mean = 0;
        for (size_t i = 0; i < points.size(); ++i)
            for (int m = 0; m < 2; ++m) {
                const double e = std::abs(double(gpu[i][m]) - taps(m, vec3(points[i]), r));
                worst = std::max(worst, e);
                mean += e / double(2 * points.size());
            }
        // llvmpipe agrees exactly (float weights); hardware filtering may use 8-bit weights.
        EXPECT_LE(worst, 1.0 / 256.0);
        std::printf("pcf radius %d: gather vs tap loop worst %.5f mean %.6f\n", r, worst, mean);
    }
    glBindTextureUnit(atl::lighting::k_shadow_unit, 0);
    glBindSampler(atl::lighting::k_shadow_unit, 0);
    glDeleteSamplers(1, &sampler);
    glDeleteTextures(1, &tex);
    glDeleteProgram(program);
}

TEST(LightingGLTest, SceneRendersWithVisibleShadows) {
    auto lit = scene_host();
    const auto with = render(*lit);
    auto unlit =
        scene_host({"lighting.directional_light[sun].shadows=false", "lighting.directional_light[fill].shadows=false"});
    const auto without = render(*unlit);
    ASSERT_EQ(bad_pixels(with), 0u);
    size_t shadowed = 0, brighter = 0;
    for (size_t i = 0; i < with.pixels.size(); i += 4) {
        const float a = with.pixels[i] + with.pixels[i + 1] + with.pixels[i + 2];
        const float b = without.pixels[i] + without.pixels[i + 1] + without.pixels[i + 2];
        shadowed += a < b - 0.03f;
        brighter += a > b + 1e-3f; // a shadow only ever removes light
    }
    const double fraction = double(shadowed) / double(with.width * with.height);
    std::printf("shadowed pixels: %.1f%%\n", 100.0 * fraction);
    EXPECT_GT(fraction, 0.05) << "the casters should shadow a visible part of the terrain";
    EXPECT_LT(fraction, 0.6) << "most of the view is shadowed: acne or a wrong shadow matrix";
    EXPECT_EQ(brighter, 0u);
}

// llvmpipe renders this scene bit for bit the same run to run (0/255 against the golden, which
// even survived the move to entities and one shadow-map array). The limits leave room for a
// Mesa version moving a few edge pixels and sit below the smallest change that must fail
// (GoldenFailsWhenTheFeatureBreaks: ten times the bias, max 14/255, mean 0.068/255).
constexpr float k_golden_max = 10.0f;
constexpr double k_golden_mean = 0.04;

TEST(LightingGLTest, MatchesGoldenImage) {
    auto host = scene_host();
    const auto r = compare_golden(render(*host), source_dir() / "plugins/lighting/tests/golden/lighting.png",
                                  k_golden_max, k_golden_mean);
    std::printf("%s\n", r.message.c_str());
    EXPECT_TRUE(r.pass) << r.message;
}

// The golden must fail when a feature it shows breaks or degrades.
TEST(LightingGLTest, GoldenFailsWhenTheFeatureBreaks) {
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) GTEST_SKIP();
    const std::vector<std::vector<std::string>> mutations = {
        {"lighting.directional_light[fill].shadows=false"}, // the second shadow map off
        {"lighting.pcf_radius=0"},
        {"lighting.shadow_map_size=512"},
        {"lighting.constant_bias=0.2"},                   // ten times the bias
        {"primitives.sphere[sphere0].position=0,12.5,5"}, // a caster moved by its radius
        {"lighting.spot_light[beach].enabled=false"},
        {"lighting.point_light[lagoon].intensity=1.5"}, // half the point light
    };
    for (const auto &m : mutations) {
        const auto r =
            compare_golden(render(*scene_host(m)), source_dir() / "plugins/lighting/tests/golden/lighting.png",
                           k_golden_max, k_golden_mean, true);
        std::printf("mutation %s: %s\n", m[0].c_str(), r.message.c_str());
        EXPECT_FALSE(r.pass) << m[0] << " still matches the golden: " << r.message;
    }
}

TEST(LightingGLTest, StaticShadowMapsAreRenderedOnce) {
    auto host = scene_host();
    const auto first = host->render_frame(0.0, 0);
    for (const char *p : {"lighting.upload", "lighting.shadow[sun]", "lighting.shadow[fill]"}) {
        ASSERT_NE(find(first, p), nullptr) << p;
        EXPECT_FALSE(find(first, p)->skipped) << p;
    }
    const auto second = host->render_frame(1.0 / 60, 1);
    for (const char *p : {"lighting.upload", "lighting.shadow[sun]", "lighting.shadow[fill]"})
        EXPECT_TRUE(find(second, p)->skipped) << p;
    // A moving point light re-uploads the list but leaves both shadow maps alone.
    host->apply_assignment("lighting.point_light[lagoon].position=1,5,2");
    const auto point = host->render_frame(2.0 / 60, 2);
    EXPECT_FALSE(find(point, "lighting.upload")->skipped);
    EXPECT_TRUE(find(point, "lighting.shadow[sun]")->skipped);
    // A moving directional light re-renders its own map only.
    host->apply_assignment("lighting.directional_light[sun].direction=-0.4,-0.8,-0.2");
    const auto dir = host->render_frame(3.0 / 60, 3);
    EXPECT_FALSE(find(dir, "lighting.shadow[sun]")->skipped);
    EXPECT_TRUE(find(dir, "lighting.shadow[fill]")->skipped);
    // A moving caster (another plugin's parameter) re-renders both.
    host->apply_assignment("primitives.box[box0].position=-3,7,1");
    const auto caster = host->render_frame(4.0 / 60, 4);
    EXPECT_FALSE(find(caster, "lighting.shadow[sun]")->skipped);
    EXPECT_FALSE(find(caster, "lighting.shadow[fill]")->skipped);
}

// A caster animated by time (a bobbing sphere: the primitives plugin's ATOLL_DRAWABLE_ANIMATED
// drawable) changes drawables_generation whenever the time does, so both maps re-render every
// frame while it bobs, and not while the clock stands still or nothing bobs.
TEST(LightingGLTest, AnimatedCasterReRendersShadowMapsEveryFrame) {
    auto host = scene_host();
    const char *maps[] = {"lighting.shadow[sun]", "lighting.shadow[fill]"};
    uint64_t frame = 0;
    auto next = [&](double time) { return host->render_frame(time, frame++); };
    next(0.0);
    for (int k = 1; k <= 3; ++k) {
        const auto st = next(k / 60.0);
        for (const char *p : maps) EXPECT_TRUE(find(st, p)->skipped) << p << " frame " << k << ": nothing moves";
    }
    host->apply_assignment("primitives.sphere[sphere0].bob=1.5");
    for (int k = 4; k <= 7; ++k) {
        const auto st = next(k / 60.0);
        for (const char *p : maps) EXPECT_FALSE(find(st, p)->skipped) << p << " frame " << k << ": the sphere bobs";
    }
    const auto paused = next(7 / 60.0); // the same time again: a paused clock
    for (const char *p : maps) EXPECT_TRUE(find(paused, p)->skipped) << p << " paused";
    host->apply_assignment("primitives.sphere[sphere0].bob=0");
    next(8 / 60.0); // the parameter change itself re-renders once
    const auto still = next(9 / 60.0);
    for (const char *p : maps) EXPECT_TRUE(find(still, p)->skipped) << p << " after the bobbing stopped";
}

namespace {
// Pixels a shadow darkens: darker than the same scene with both maps off.
std::vector<bool> shadow_mask(const atl::image::Image &with, const atl::image::Image &without) {
    std::vector<bool> m(with.pixels.size() / 4);
    for (size_t i = 0; i < m.size(); ++i) {
        const float a = with.pixels[4 * i] + with.pixels[4 * i + 1] + with.pixels[4 * i + 2];
        const float b = without.pixels[4 * i] + without.pixels[4 * i + 1] + without.pixels[4 * i + 2];
        m[i] = a < b - 0.03f;
    }
    return m;
}
double changed_texels(const atl::image::Image &a, const atl::image::Image &b, uint32_t used) {
    size_t n = 0;
    for (uint32_t y = 0; y < used; ++y)
        for (uint32_t x = 0; x < used; ++x) {
            const size_t i = 4 * (size_t(a.height - 1 - y) * a.width + x); // rows top to bottom
            n += std::abs(a.pixels[i] - b.pixels[i]) > 1e-4f;
        }
    return double(n) / double(used * used);
}
} // namespace

// static_cache: each map's still casters (terrain, box, the still sphere) are kept apart and the
// bobbing sphere is drawn over a copy of their depth every frame. The maps equal, texel for
// texel, those of a host drawing every caster into each map at once (static_cache=false),
// frame after frame, through a light that turns and a still caster that moves in between; and
// so they do without the terrain, where the still casters are too few triangles to be worth the
// copy and every caster is drawn again. Mutations this catches (each tried): the still depth
// not drawn again when a still caster moves (its hash without the still drawables' generation)
// or when the light turns (without the light's view), and the animated casters not drawn over
// the copy.
TEST(LightingGLTest, AnimatedCasterIsDrawnOverTheStillCastersDepth) {
    for (const bool terrain : {true, false}) {
        const std::vector<std::string> bob = {"primitives.sphere[sphere0].bob=1.5"};
        auto cached = scene_host(bob);
        auto every = bob;
        every.push_back("lighting.static_cache=false");
        auto full = scene_host(every);
        for (auto *h : {cached.get(), full.get()}) h->set_enabled("terrain", terrain);
        const char *changes[] = {nullptr,
                                 nullptr,
                                 "lighting.directional_light[sun].direction=-0.4,-0.8,-0.2",
                                 nullptr,
                                 "primitives.box[box0].position=-3,7,1",
                                 nullptr};
        std::vector<atl::image::Image> sun;
        for (int k = 0; k < 6; ++k) {
            if (changes[k])
                for (auto *h : {cached.get(), full.get()}) h->apply_assignment(changes[k]);
            const auto st = cached->render_frame(k / 60.0, k);
            EXPECT_FALSE(find(st, "lighting.shadow[sun]")->skipped) << "frame " << k << ": the sphere bobs";
            full->render_frame(k / 60.0, k);
            for (uint32_t layer : {0u, 1u}) {
                const auto a = cached->read_resource("shadow.maps", layer),
                           b = full->read_resource("shadow.maps", layer);
                ASSERT_EQ(a.pixels.size(), b.pixels.size());
                size_t differ = 0;
                for (size_t i = 0; i < a.pixels.size(); i += 4) differ += a.pixels[i] != b.pixels[i];
                EXPECT_EQ(differ, 0u) << (terrain ? "" : "no terrain, ") << "frame " << k << ", map " << layer
                                      << ": texels unlike one draw of every caster";
                if (layer == 0) sun.push_back(a);
            }
        }
        // The sphere moved between frames, and a part of the map with it only.
        const double moved = changed_texels(sun[0], sun[1], 1024);
        EXPECT_GT(moved, 0.0);
        EXPECT_LT(moved, 0.05);
    }
}

// shadow_fit=scene_bounds: the volume fitted to the casters' boxes (terrain, primitives) casts
// the same shadows as a manual volume wide enough for everything, with a sphere lifted high above
// the manual default's reach; moving a caster re-fits the whole map (a large part of its texels change, where a
// manual volume changes only the caster's few), and re-renders it.
TEST(LightingGLTest, ShadowVolumeFittedToTheCasters) {
    const std::vector<std::string> high = {"primitives.sphere[sphere0].position=0,26,5",
                                           "lighting.shadow_map_size=2048"};
    auto with_fit = high, without = high, wide = high;
    with_fit.push_back("lighting.shadow_fit=scene_bounds");
    wide.insert(wide.end(), {"lighting.shadow_radius=80", "lighting.shadow_map_size=4096"});
    without.insert(without.end(),
                   {"lighting.directional_light[sun].shadows=false", "lighting.directional_light[fill].shadows=false"});
    auto fit_host = scene_host(with_fit);
    const auto fitted = render(*fit_host);
    const auto reference = render(*scene_host(wide));
    const auto unshadowed = render(*scene_host(without));
    ASSERT_EQ(bad_pixels(fitted), 0u);
    const auto a = shadow_mask(fitted, unshadowed), b = shadow_mask(reference, unshadowed);
    size_t differ = 0, shadowed = 0;
    for (size_t i = 0; i < a.size(); ++i) differ += a[i] != b[i], shadowed += b[i];
    std::printf("fitted vs wide manual volume: %zu of %zu shadowed pixels differ\n", differ, shadowed);
    EXPECT_GT(shadowed, a.size() / 20);
    EXPECT_LT(double(differ), 0.05 * double(shadowed)) << "a caster is missing from the fitted volume";

    // Moving the lifted sphere re-fits: the map is re-rendered and a large part of it changes.
    const auto map0 = fit_host->read_resource("shadow.maps", 0);
    fit_host->apply_assignment("primitives.sphere[sphere0].position=0,18,5");
    const auto st = fit_host->render_frame(1.0 / 60, 1);
    EXPECT_FALSE(find(st, "lighting.shadow[sun]")->skipped);
    EXPECT_FALSE(find(st, "lighting.upload")->skipped) << "the re-fitted shadow matrices must be uploaded";
    // ... and the frame equals one rendered from scratch with the sphere there.
    auto fresh_args = with_fit;
    fresh_args.push_back("primitives.sphere[sphere0].position=0,18,5");
    const auto moved_image = fit_host->read_resource("scene.color");
    const auto fresh = render(*scene_host(fresh_args));
    EXPECT_LE(atl::image::compare(moved_image, fresh).max, 1e-3f);
    const double refit = changed_texels(map0, fit_host->read_resource("shadow.maps", 0), 2048);
    // The same move in the wide manual volume touches only the sphere's texels.
    auto manual = scene_host(wide);
    render(*manual);
    const auto m0 = manual->read_resource("shadow.maps", 0);
    manual->apply_assignment("primitives.sphere[sphere0].position=0,18,5");
    manual->render_frame(1.0 / 60, 1);
    const double moved = changed_texels(m0, manual->read_resource("shadow.maps", 0), 4096);
    std::printf("texels changed by the move: fitted %.1f%%, manual %.1f%%\n", 100 * refit, 100 * moved);
    EXPECT_GT(refit, 0.2); // 39% measured: texels empty in both (no caster) stay at 1
    EXPECT_LT(moved, 0.05);
}

// A caster without a box makes the fitted volume unknown: the host warns once, naming the plugin
// and the drawable, and the maps keep the manual volume (the caster draws nothing, so the image
// is the manual scene's).
TEST(LightingGLTest, FittedVolumeFallsBackForACasterWithoutBounds) {
    std::ifstream in(source_dir() / "scenes/lighting.json");
    auto json = nlohmann::ordered_json::parse(in);
    json["plugins"]["org.atoll.test.boundless"] = nlohmann::ordered_json::object();
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir(), test_plugin_dir()}));
    host->apply_scene(atl::scene::parse_scene(json.dump(), "lighting+boundless.json"));
    host->settings().width = 320;
    host->settings().height = 180;
    for (const char *a :
         {"terrain.mesh_resolution=129", "lighting.shadow_map_size=1024", "lighting.shadow_fit=scene_bounds"})
        host->apply_assignment(a);
    LogCapture log;
    render(*host, 0);
    const auto image = render(*host, 1);
    const std::string warning = "org.atoll.test.boundless: drawable 'boundless.caster' declares no bounds";
    EXPECT_TRUE(log.contains(warning)) << log.all();
    EXPECT_EQ(std::count_if(log.lines().begin(), log.lines().end(),
                            [&](const std::string &l) { return l.find(warning) != std::string::npos; }),
              1)
        << "warned every frame:\n"
        << log.all();
    EXPECT_LE(atl::image::compare(image, render(*scene_host())).max, 1e-3f);
}

TEST(LightingGLTest, NoShadowCastersMeansNoShadowPasses) {
    auto host =
        scene_host({"lighting.directional_light[sun].shadows=false", "lighting.directional_light[fill].enabled=false"});
    const auto stats = host->render_frame(0.0, 0);
    for (const auto &p : stats.passes) EXPECT_EQ(p.name.find("lighting.shadow"), std::string::npos) << p.name;
    EXPECT_NE(find(stats, "lighting.upload"), nullptr);
    // Switching a caster back on brings its pass back.
    host->apply_assignment("lighting.directional_light[sun].shadows=true");
    EXPECT_NE(find(host->render_frame(1.0 / 60, 1), "lighting.shadow[sun]"), nullptr);
}

// The plugin's stress catalogue (stress.json, what `atoll stress` runs on any scene) on
// scenes/lighting.json, through the same runner; then what needs this scene's own geometry.
TEST(LightingGLTest, StabilityCasesRenderWithoutNaN) {
    auto host = scene_host();
    const auto path = source_dir() / "plugins/lighting/stress.json";
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto cases =
        atl::metrics::parse_stress_file(text, path.string(), "org.atoll.lighting", host->settings().camera);
    ASSERT_GE(cases.size(), 20u);
    const atl::metrics::HostSnapshot start(*host);
    for (const auto &c : cases) {
        start.restore(*host);
        const auto r = atl::metrics::run_stress_case(*host, c, 0.0);
        EXPECT_TRUE(r.pass) << c.name << ": " << r.detail;
    }
    // A light exactly on the box's face, with no attenuation to soften the distance of 0.
    start.restore(*host);
    for (const char *a :
         {"lighting.point_light[lagoon].position=-4,4,3.25", "lighting.point_light[lagoon].attenuation_constant=0"})
        host->apply_assignment(a);
    const auto image = render(*host);
    EXPECT_EQ(bad_pixels(image), 0u);
    EXPECT_LT(*std::max_element(image.pixels.begin(), image.pixels.end()), 65504.0f);
}

namespace {
std::unique_ptr<atl::host::Engine> spots_host(std::vector<std::string> assignments = {}) {
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir()}));
    host->apply_scene(atl::scene::load_scene_file((source_dir() / "scenes/lighting_spots.json").string()));
    host->settings().width = 320;
    host->settings().height = 180;
    host->apply_assignment("terrain.mesh_resolution=129");
    for (const auto &a : assignments) host->apply_assignment(a);
    return host;
}
size_t darker_pixels(const atl::image::Image &a, const atl::image::Image &b) {
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); i += 4)
        n += a.pixels[i] + a.pixels[i + 1] + a.pixels[i + 2] < b.pixels[i] + b.pixels[i + 1] + b.pixels[i + 2] - 0.03f;
    return n;
}
} // namespace

// scenes/lighting_spots.json: three spot lights, two casting: one instance of the shadow pass per
// caster, named after it, each on its own layer of shadow.maps; each spot's shadow darkens pixels
// its own map alone accounts for.
TEST(LightingGLTest, SpotLightsCastPerspectiveShadows) {
    auto host = spots_host();
    const auto stats = host->render_frame(0, 0);
    std::vector<std::string> shadow_passes;
    for (const auto &p : stats.passes)
        if (p.name.rfind("lighting.shadow", 0) == 0) shadow_passes.push_back(p.name);
    EXPECT_EQ(shadow_passes, (std::vector<std::string>{"lighting.shadow[tower]", "lighting.shadow[pier]"}));
    const auto with = host->read_resource("scene.color");
    ASSERT_EQ(bad_pixels(with), 0u);
    EXPECT_NO_THROW(host->read_resource("shadow.maps", 1));
    EXPECT_THROW(host->read_resource("shadow.maps", 2), std::runtime_error);
    for (const char *spot : {"tower", "pier"}) {
        SCOPED_TRACE(spot);
        auto off = spots_host({std::string("lighting.spot_light[") + spot + "].shadows=false"});
        const auto without = render(*off);
        const size_t n = darker_pixels(with, without);
        std::printf("pixels shadowed by spot '%s': %zu\n", spot, n);
        EXPECT_GT(n, 100u) << "the spot's shadow should show";
        EXPECT_EQ(darker_pixels(without, with), 0u) << "a shadow only ever removes light";
    }
}

// The map array follows the casters: a third caster re-creates it with three layers and renders
// all three maps (the new array starts empty); switching every caster off removes the pass and
// the shadow code (the lit passes see no shadow.maps).
TEST(LightingGLTest, ShadowMapArrayFollowsTheCasterCount) {
    auto host = spots_host();
    host->render_frame(0, 0);
    EXPECT_TRUE(find(host->render_frame(0.1, 1), "lighting.shadow[tower]")->skipped);
    host->apply_assignment("lighting.spot_light[hut].shadows=true");
    const auto three = host->render_frame(0.2, 2);
    for (const char *p : {"lighting.shadow[tower]", "lighting.shadow[pier]", "lighting.shadow[hut]"}) {
        ASSERT_NE(find(three, p), nullptr) << p;
        EXPECT_FALSE(find(three, p)->skipped) << p;
    }
    EXPECT_NO_THROW(host->read_resource("shadow.maps", 2));
    host->apply_assignment("lighting.shadow_map_size=512"); // resized: re-rendered
    const auto smaller = host->render_frame(0.3, 3);
    EXPECT_FALSE(find(smaller, "lighting.shadow[hut]")->skipped);
    EXPECT_EQ(host->read_resource("shadow.maps", 0).width, 512u);
    for (const char *spot : {"tower", "pier", "hut"})
        host->apply_assignment(std::string("lighting.spot_light[") + spot + "].shadows=false");
    const auto none = host->render_frame(0.4, 4);
    for (const auto &p : none.passes) EXPECT_EQ(p.name.find("lighting.shadow"), std::string::npos) << p.name;
    EXPECT_THROW(host->read_resource("shadow.maps"), std::runtime_error);
}

// 64 shadow-casting lights at 2048^2 would take 1 GiB: refused with the sizes and the fix, not a
// GL error; at 512^2 all 64 maps render.
TEST(LightingGLTest, SixtyFourShadowCastersAndTheMemoryLimit) {
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir()}));
    host->apply_scene(atl::scene::parse_scene(R"({"atoll_scene": 1, "output": {"width": 160, "height": 90},
        "camera": {"position": [0, 8, 12]}, "plugins": {"sky": {}, "lighting": {"params": {"shadow_map_size": "2048"}},
        "primitives": {"entities": {"sphere": [{"name": "s", "position": [0, 1, 0]}],
                                    "plane": [{"name": "ground", "position": [0, 0, 0], "size": 20}]}}}})",
                                              "many_casters.json"));
    for (int k = 0; k < 64; ++k) {
        const std::string name = "sun" + std::to_string(k);
        host->add_entity("lighting", "directional_light", name);
        host->apply_assignment("lighting.directional_light[" + name + "].intensity=0.02");
        host->apply_assignment("lighting.directional_light[" + name + "].direction=" +
                               std::to_string(std::cos(k * 0.1)) + ",-1," + std::to_string(std::sin(k * 0.1)));
    }
    LogCapture log;
    try {
        host->render_frame(0, 0);
        ADD_FAILURE() << "64 maps of 2048^2 should be refused";
    } catch (const std::runtime_error &e) {
        EXPECT_NE(std::string(e.what()).find("shadow.maps"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(log.contains("64 shadow-casting lights at shadow_map_size 2048 need 1024 MiB")) << log.all();
    EXPECT_TRUE(log.contains("lower shadow_map_size")) << log.all();
    host->apply_assignment("lighting.shadow_map_size=512");
    const auto stats = host->render_frame(0, 1);
    size_t maps = 0;
    for (const auto &p : stats.passes) maps += p.name.rfind("lighting.shadow[", 0) == 0;
    EXPECT_EQ(maps, 64u);
    EXPECT_EQ(bad_pixels(host->read_resource("scene.color")), 0u);
}

// Any number of point lights: 0, 1 and 1,000 render without NaN; the light buffer grows with
// the count (1,000 would not fit the seed's fixed 260-light buffer) and light adds up.
TEST(LightingGLTest, AThousandPointLights) {
    auto host =
        scene_host({"lighting.directional_light[sun].enabled=false", "lighting.directional_light[fill].enabled=false",
                    "lighting.spot_light[beach].enabled=false", "lighting.point_light[lagoon].enabled=false"});
    const auto dark = render(*host);
    double previous = 0;
    int added = 0;
    for (int n : {1, 1000}) {
        for (; added < n; ++added) {
            const std::string name = "p" + std::to_string(added);
            host->add_entity("lighting", "point_light", name);
            host->apply_assignment("lighting.point_light[" + name + "].position=" + spiral(added, 1000));
            host->apply_assignment("lighting.point_light[" + name + "].intensity=0.02");
        }
        const auto t0 = std::chrono::steady_clock::now();
        const auto image = render(*host, uint64_t(n));
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        ASSERT_EQ(bad_pixels(image), 0u);
        double sum = 0;
        for (size_t i = 0; i < image.pixels.size(); i += 4) sum += image.pixels[i] - dark.pixels[i];
        std::printf("%d point lights at 320x180: frame %.0f ms, mean added red %.4f\n", n, ms,
                    sum / double(image.width * image.height));
        EXPECT_GT(sum, previous);
        previous = sum;
    }
}

// The lit shaders are compiled for the scene's light counts up to k_max_specialized_lights and
// generic above; both must shade alike. Thirteen extra lights of intensity 0 push the scene's 4
// past the limit without adding light: the images agree within 1/255 (they are equal here).
TEST(LightingGLTest, SpecialisedAndGenericLitShadersAgree) {
    auto host = scene_host();
    const auto specialised = render(*host);
    for (int k = 0; k < 13; ++k) {
        host->add_entity("lighting", "point_light", "zero" + std::to_string(k));
        host->apply_assignment("lighting.point_light[zero" + std::to_string(k) + "].intensity=0");
    }
    const auto generic = render(*host, 1);
    const auto d = atl::image::compare_rgb(atl::image::encode_srgb(specialised), atl::image::encode_srgb(generic));
    std::printf("specialised vs generic: max %.3f/255, mean %.5f/255\n", d.max * 255.0f, d.mean * 255.0);
    EXPECT_LE(d.max, 1.0f / 255.0f);
}

// `count` ranged point lights on the spiral, each reaching `range`.
void add_ranged_lights(atl::host::Engine &host, int count, float range) {
    for (int k = 0; k < count; ++k) {
        const std::string name = "ranged" + std::to_string(k);
        host.add_entity("lighting", "point_light", name);
        host.apply_assignment("lighting.point_light[" + name + "].position=" + spiral(k, count));
        host.apply_assignment("lighting.point_light[" + name + "].range=" + std::to_string(range));
        host.apply_assignment("lighting.point_light[" + name + "].color=1,0.6,0.3");
    }
}

// Clustered shading gives the image that looping over every light gives (within 1/255), the
// cluster pass exists only while clustering is on, `auto` turns it on from its threshold, and
// the ranged lights do light the scene (so the comparison is not of two images without them).
TEST(LightingGLTest, ClusteredShadingMatchesLoopingOverEveryLight) {
    auto host = scene_host({"lighting.clustering=off"});
    const auto unlit = render(*host);
    add_ranged_lights(*host, 100, 5.0f);
    auto stats = host->render_frame(0.0, 0);
    EXPECT_EQ(find(stats, "lighting.cluster"), nullptr);
    const auto every = host->read_resource("scene.color");
    host->apply_assignment("lighting.clustering=on");
    stats = host->render_frame(0.0, 1);
    EXPECT_NE(find(stats, "lighting.cluster"), nullptr);
    const auto clustered = host->read_resource("scene.color");
    const auto d = atl::image::compare_rgb(atl::image::encode_srgb(every), atl::image::encode_srgb(clustered));
    const auto lit = atl::image::compare_rgb(atl::image::encode_srgb(unlit), atl::image::encode_srgb(every));
    std::printf("clustered vs every light: max %.3f/255, mean %.5f/255; the 100 lights add mean %.3f/255\n",
                d.max * 255.0f, d.mean * 255.0, lit.mean * 255.0);
    EXPECT_LE(d.max, 1.0f / 255.0f);
    EXPECT_GT(lit.mean, 2.0f / 255.0f);
    EXPECT_EQ(bad_pixels(clustered), 0u);

    host->apply_assignment("lighting.clustering=auto"); // 100 ranged lights: past the threshold
    EXPECT_NE(find(host->render_frame(0.0, 2), "lighting.cluster"), nullptr);
    for (int k = 8; k < 100; ++k) host->remove_entity("lighting", "point_light", "ranged" + std::to_string(k));
    EXPECT_EQ(find(host->render_frame(0.0, 3), "lighting.cluster"), nullptr); // 8: below it
}

// A geometry plugin built for one light-list layout refuses another, naming both versions,
// instead of mis-reading it (atl::lighting::Bindings, the SDK's lit-pass helper).
TEST(LightingGLTest, ALightListOfAnotherLayoutIsRefusedNamingBothVersions) {
    static GLuint buffer = 0;
    glCreateBuffers(1, &buffer);
    atl::lighting::Header head{};
    head.layout_version = atl::lighting::k_layout_version + 1;
    glNamedBufferStorage(buffer, atl::lighting::Header::bytes_for(1), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glNamedBufferSubData(buffer, 0, sizeof head, &head);
    atoll_pass_services services{};
    services.struct_size = sizeof services;
    services.texture = [](const atoll_pass_context *, const char *) -> uint32_t { return 0; };
    services.buffer = [](const atoll_pass_context *, const char *name) -> uint32_t {
        return std::string(name) == "lights.data" ? buffer : 0;
    };
    atoll_pass_context c{};
    c.struct_size = sizeof c;
    c.services = &services;
    const atl::PassContext ctx(&c);
    atl::lighting::Bindings bindings;
    try {
        bindings.bind(ctx, atl::lighting::features(ctx));
        ADD_FAILURE() << "a light list of layout version 4 was bound";
    } catch (const atl::Error &e) {
        EXPECT_STREQ(e.what(), "lights.data has light-list layout version 4, but this plugin reads version 3; rebuild "
                               "it against the SDK of the lighting plugin in use");
    }
    head.layout_version = atl::lighting::k_layout_version;
    glNamedBufferSubData(buffer, 0, sizeof head, &head);
    EXPECT_NO_THROW(bindings.bind(ctx, atl::lighting::features(ctx)));
    bindings.unbind();
    glDeleteBuffers(1, &buffer);
}

TEST(LightingGLTest, InvalidShadowRangeIsAClearError) {
    LogCapture logs;
    auto host = scene_host({"lighting.shadow_near=10", "lighting.shadow_far=5"});
    EXPECT_THROW(host->render_frame(0.0, 0), std::runtime_error);
    EXPECT_TRUE(logs.contains("shadow_far")) << logs.all();
}

// The README's shadow-error and acne tables, as properties: the error against a finer, wider
// reference falls as the map grows (at every PCF radius), and acne never grows with any of the
// three biases. By default a corner of each table at 320x180, in seconds; with
// ATOLL_LIGHTING_NUMBERS=1 the README's whole tables at 640x360 (minutes on llvmpipe), checked the
// same way. Frame times are a benchmark (benchmarks/SceneBenchmark.cpp).
bool readme_tables() { return std::getenv("ATOLL_LIGHTING_NUMBERS") != nullptr; }

TEST(LightingGLTest, ShadowErrorFallsAsTheMapGrows) {
    const bool full = readme_tables();
    const std::string reference_size = full ? "8192" : "4096";
    const std::vector<std::string> sizes = full ? std::vector<std::string>{"512", "1024", "2048", "4096"}
                                                : std::vector<std::string>{"512", "1024", "2048"};
    const std::vector<int> radii = full ? std::vector<int>{0, 1, 2, 3} : std::vector<int>{1, 3};
    auto host = scene_host(
        {"terrain.mesh_resolution=257", "lighting.shadow_map_size=" + reference_size, "lighting.pcf_radius=3"});
    if (full) host->settings().width = 640, host->settings().height = 360;
    const auto reference = atl::image::encode_srgb(render(*host));
    std::printf("reference %sx%s, PCF 3, %ux%u\nmap,pcf,rmse,psnr_db\n", reference_size.c_str(), reference_size.c_str(),
                host->settings().width, host->settings().height);
    uint64_t frame = 1;
    for (int pcf : radii) {
        std::vector<double> errors;
        for (const auto &size : sizes) {
            host->apply_assignment("lighting.shadow_map_size=" + size);
            host->apply_assignment("lighting.pcf_radius=" + std::to_string(pcf));
            const auto im = render(*host, frame++);
            ASSERT_EQ(bad_pixels(im), 0u) << size << " PCF " << pcf;
            errors.push_back(atl::metrics::rmse(atl::image::encode_srgb(im), reference));
            std::printf("%s,%d,%.5f,%.2f\n", size.c_str(), pcf, errors.back(), atl::metrics::psnr(errors.back(), 1.0));
        }
        // Each step no worse (PCF 0 levels off at the reference's own blur), the whole range better.
        for (size_t k = 1; k < errors.size(); ++k)
            EXPECT_LE(errors[k], errors[k - 1] * 1.05) << sizes[k] << " against " << sizes[k - 1] << ", PCF " << pcf;
        EXPECT_LT(errors.back(), 0.75 * errors.front())
            << "PCF " << pcf << ": " << sizes.back() << " against " << sizes.front();
        EXPECT_GT(errors.front(), 0.0) << "PCF " << pcf << ": the smallest map cannot match the reference";
    }
}

TEST(LightingGLTest, AcneFallsAsEveryBiasGrows) {
    const bool full = readme_tables();
    const std::vector<std::string> constant =
        full ? std::vector<std::string>{"0", "0.02", "0.1"} : std::vector<std::string>{"0", "0.02"};
    const std::vector<std::string> slope =
        full ? std::vector<std::string>{"0", "1.5", "4"} : std::vector<std::string>{"0", "1.5"};
    const std::vector<std::string> offset =
        full ? std::vector<std::string>{"0", "0.05", "0.2"} : std::vector<std::string>{"0", "0.05"};
    Acne acne(full ? 640 : 320, full ? 360 : 180);
    std::printf("constant_bias,slope_bias,normal_offset,acne_percent\n");
    // rate[b][s][o]
    std::vector<std::vector<std::vector<double>>> rate(constant.size(), std::vector<std::vector<double>>(slope.size()));
    uint64_t frame = 1;
    for (size_t b = 0; b < constant.size(); ++b)
        for (size_t sl = 0; sl < slope.size(); ++sl)
            for (size_t o = 0; o < offset.size(); ++o) {
                rate[b][sl].push_back(acne.rate(constant[b], slope[sl], offset[o], frame++));
                std::printf("%s,%s,%s,%.2f\n", constant[b].c_str(), slope[sl].c_str(), offset[o].c_str(),
                            100.0 * rate[b][sl][o]);
            }
    // One pixel in ten thousand of slack: the lit set's edge moves with the map's texels.
    constexpr double k_slack = 1e-4;
    for (size_t b = 0; b < constant.size(); ++b)
        for (size_t sl = 0; sl < slope.size(); ++sl)
            for (size_t o = 0; o < offset.size(); ++o) {
                const std::string at = constant[b] + "/" + slope[sl] + "/" + offset[o];
                if (b) {
                    EXPECT_LE(rate[b][sl][o], rate[b - 1][sl][o] + k_slack) << "a larger constant bias at " << at;
                }
                if (sl) {
                    EXPECT_LE(rate[b][sl][o], rate[b][sl - 1][o] + k_slack) << "a larger slope bias at " << at;
                }
                if (o) {
                    EXPECT_LE(rate[b][sl][o], rate[b][sl][o - 1] + k_slack) << "a larger normal offset at " << at;
                }
            }
    EXPECT_GT(rate[0][0][0], 0.5) << "without biases the grazing sun speckles most of the lit side";
}

// terrain.shadow_caster_step draws every step-th grid vertex into the shadow maps: the shadows
// stay (their error is a small part of what they add to the image) and the error grows with
// the step, which shows that the step reaches the maps.
TEST(LightingGLTest, CoarserTerrainCasterKeepsTheShadows) {
    const auto unshadowed =
        render(*scene_host({"terrain.mesh_resolution=257", "lighting.directional_light[sun].shadows=false",
                            "lighting.directional_light[fill].shadows=false"}));
    const auto fine = render(*scene_host({"terrain.mesh_resolution=257"}));
    const auto step2 = render(*scene_host({"terrain.mesh_resolution=257", "terrain.shadow_caster_step=2"}));
    const auto step4 = render(*scene_host({"terrain.mesh_resolution=257", "terrain.shadow_caster_step=4"}));
    const double shadows = atl::metrics::rmse(fine, unshadowed), e2 = atl::metrics::rmse(fine, step2),
                 e4 = atl::metrics::rmse(fine, step4);
    std::printf("RMSE against the full caster: step 2 %.5f, step 4 %.5f; the shadows themselves %.5f\n", e2, e4,
                shadows);
    EXPECT_GT(e2, 0.0);
    EXPECT_GT(e4, e2);
    EXPECT_LT(e2, 0.1 * shadows);
    EXPECT_EQ(bad_pixels(step4), 0u);
}
