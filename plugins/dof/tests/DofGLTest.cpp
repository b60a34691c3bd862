// Depth of field on llvmpipe: the stability cases (zero aperture is the sharp image bit for
// bit, sigma 0 and 1000, a constant image stays constant, NaN does not spread, focus on the
// sky, focus at the focal length, near/far 1e7), no bleeding across a depth edge, the graph
// without the plugin, the variants against the full-resolution blur, the autofocus easing,
// the thin lens against an accumulation of pinhole cameras, and a golden of scenes/dof.json.
#include "gl_test_support.hpp"
#include "dof_reference.hpp"

#include "image/image.hpp"
#include "metrics/image_metrics.hpp"
#include "scene/scene_file.hpp"

#include <algorithm>
#include <cmath>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {
const std::string k_pattern = "org.atoll.test.dof_pattern";

std::unique_ptr<atl::host::Engine> pattern_host(const std::vector<std::string> &assignments, uint32_t w = 48,
                                                uint32_t h = 24) {
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir(), test_plugin_dir()}));
    host->load_plugins({k_pattern, "dof"});
    host->settings().width = w;
    host->settings().height = h;
    host->settings().camera.near_plane = 0.1f;
    host->settings().camera.far_plane = 1000.0f;
    for (const auto &a : assignments) host->apply_assignment(a);
    return host;
}
// A transient resource lives until its last reader: each image is its own frame's output.
atl::image::Image read(atl::host::Engine &host, const std::string &resource, double time = 0.0, uint64_t frame = 0) {
    host.settings().output = resource;
    host.render_frame(time, frame);
    auto image = host.read_resource(resource);
    host.settings().output.clear();
    return image;
}
atl::image::Image post(atl::host::Engine &host, double time = 0.0, uint64_t frame = 0) {
    return read(host, "post.color", time, frame);
}
atl::image::Image sharp_of(atl::host::Engine &host) { return read(host, "scene.color", 0.0, 0); }
std::unique_ptr<atl::host::Engine> scene_host(const std::vector<std::string> &assignments = {}, uint32_t w = 320,
                                              uint32_t h = 180) {
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir(), test_plugin_dir()}));
    host->apply_scene(atl::scene::load_scene_file((source_dir() / "scenes/dof.json").string()));
    host->settings().width = w;
    host->settings().height = h;
    host->apply_assignment("lighting.shadow_map_size=512");
    for (const auto &a : assignments) host->apply_assignment(a);
    return host;
}
uint64_t non_finite(const atl::image::Image &im) {
    const auto n = atl::metrics::count_non_finite(im);
    return n.nan_pixels + n.inf_pixels;
}
size_t differing(const atl::image::Image &a, const atl::image::Image &b, float tolerance) {
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); i += 4)
        for (int c = 0; c < 3; ++c) {
            if (std::abs(a.pixels[i + c] - b.pixels[i + c]) > tolerance) {
                ++n;
                break;
            }
        }
    return n;
}
std::vector<std::string> names(const atl::host::FrameStats &stats) {
    std::vector<std::string> out;
    for (const auto &p : stats.passes) out.push_back(p.name);
    return out;
}
const std::vector<std::vector<std::string>> k_variants = {
    {"dof.resolution=full", "dof.taps=discrete"},
    {"dof.resolution=full", "dof.taps=bilinear"},
    {"dof.resolution=half", "dof.taps=discrete"},
    {"dof.resolution=half", "dof.taps=bilinear"},
};
std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string> &b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}
} // namespace

TEST(DofGLTest, ZeroApertureIsTheSharpImageExactly) {
    auto host = scene_host({"dof.aperture_mm=0"});
    const auto sharp = sharp_of(*host);
    host->settings().output = "post.color";
    const auto stats = host->render_frame(0.0, 0);
    EXPECT_EQ(host->read_resource("post.color").pixels, sharp.pixels);
    for (const auto &n : names(stats)) EXPECT_EQ(n.find("dof.blur"), std::string::npos) << n << " ran for a pinhole";
    // The seed with sigma 0 is the sharp image too.
    host->apply_assignment("dof.mode=seed");
    host->apply_assignment("dof.sigma=0");
    EXPECT_EQ(post(*host).pixels, sharp.pixels);
}

TEST(DofGLTest, VisibleDepthOfFieldAndNoNaN) {
    auto host = scene_host();
    const auto sharp = sharp_of(*host);
    const auto blurred = post(*host);
    EXPECT_EQ(non_finite(blurred), 0u);
    EXPECT_GT(differing(sharp, blurred, 0.02f), sharp.width * sharp.height / 10) << "a tenth of the image should blur";
    // The focused sphere's centre stays sharp: pixel (160, 99) of 320x180 is on it.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(blurred.at(160, 99)[c], sharp.at(160, 99)[c], 0.01f);
    host->render_frame(0.0, 1);
    EXPECT_EQ(host->output_resource(), "display.color");
}

TEST(DofGLTest, ConstantImageStaysConstant) {
    for (const auto &variant : k_variants) {
        for (const char *mode : {"dof.mode=seed", "dof.mode=thin_lens"}) {
            auto host = pattern_host(with({mode, "dof.aperture_mm=5000", "dof.sigma=7", "dof.focus_distance=0.5",
                                           "org.atoll.test.dof_pattern.color=0.3,2.5,1000"},
                                          variant));
            const auto im = post(*host);
            const auto sharp = sharp_of(*host);
            const float *c = sharp.at(0, 0); // 0.3 as llvmpipe stores it in a half
            for (size_t i = 0; i < im.pixels.size(); i += 4) {
                ASSERT_EQ(im.pixels[i], c[0]) << mode << " " << variant[0] << " " << variant[1];
                ASSERT_EQ(im.pixels[i + 1], 2.5f);
                ASSERT_EQ(im.pixels[i + 2], 1000.0f);
            }
        }
    }
}

TEST(DofGLTest, SigmaZeroAndSigmaThousand) {
    for (const auto &variant : k_variants) {
        auto host = scene_host(with({"dof.mode=seed", "dof.sigma=1000", "dof.focus_v=1"}, variant), 96, 54);
        const auto im = post(*host);
        EXPECT_EQ(non_finite(im), 0u) << variant[0] << " " << variant[1];
        host->apply_assignment("dof.sigma=0");
        EXPECT_EQ(post(*host, 0.0, 1).pixels, sharp_of(*host).pixels) << variant[0];
        host->apply_assignment("dof.sigma=1000");
        host->apply_assignment("dof.mode=thin_lens");
        EXPECT_EQ(non_finite(post(*host, 0.0, 2)), 0u) << variant[0] << " " << variant[1];
    }
}

// 0, 65504, NaN and +Inf blocks in a constant background: the blur leaves NaN and Inf out, so
// neither reaches a neighbour, and the composite replaces them by their neighbours' blur.
TEST(DofGLTest, NaNAndInfDoNotSpread) {
    for (const auto &variant : k_variants) {
        for (const char *mode : {"dof.mode=seed", "dof.mode=thin_lens"}) {
            auto host = pattern_host(with({mode, "org.atoll.test.dof_pattern.pattern=special", "dof.aperture_mm=5000",
                                           "dof.sigma=3", "dof.focus_distance=0.5"},
                                          variant));
            const auto im = post(*host);
            EXPECT_EQ(non_finite(im), 0u) << mode << " " << variant[0] << " " << variant[1];
            // Far from the blocks the background is untouched.
            EXPECT_EQ(im.at(47, 0)[0], 0.25f) << mode << " " << variant[0];
        }
    }
    // Without blur (pinhole) a NaN pixel still does not leave the pass.
    auto host = pattern_host({"org.atoll.test.dof_pattern.pattern=special", "dof.aperture_mm=0"});
    EXPECT_EQ(non_finite(post(*host)), 0u);
}

TEST(DofGLTest, FocusOnTheSkyAtTheFocalLengthAndNearFarTenMillion) {
    const std::vector<std::vector<std::string>> cases = {
        {"dof.mode=seed", "dof.focus_v=1"},                            // the seed's point: the top edge, sky
        {"dof.mode=thin_lens", "dof.autofocus=true", "dof.focus_v=1"}, // autofocus on the sky: far plane
        {"dof.mode=thin_lens", "dof.focus_distance=0.05"},             // = focal length
        {"dof.mode=thin_lens", "dof.focus_distance=0.001"},            // inside it
        {"dof.mode=thin_lens", "dof.focus_distance=10000000"},
    };
    for (const auto &c : cases) {
        for (bool deep : {false, true}) {
            auto host = scene_host(c, 96, 54);
            if (deep) {
                host->settings().camera.near_plane = 1e-4f;
                host->settings().camera.far_plane = 1e3f;
            }
            const auto im = post(*host);
            EXPECT_EQ(non_finite(im), 0u) << c.back() << (deep ? " near/far 1e7" : "");
            float peak = 0;
            for (float v : im.pixels) peak = std::max(peak, v);
            EXPECT_LT(peak, 64.0f) << c.back();
        }
    }
    // The seed's point (the top edge) focuses the sky: the sky stays sharp and the sphere at
    // the centre blurs; focused at the centre, the sphere keeps its outline.
    auto top = scene_host({"dof.mode=seed", "dof.focus_v=1"}, 96, 54);
    auto centre = scene_host({"dof.mode=seed"}, 96, 54);
    const auto a = post(*top), b = post(*centre);
    const auto sharp = sharp_of(*top);
    for (uint32_t x = 0; x < 96; ++x) EXPECT_EQ(a.at(x, 0)[2], sharp.at(x, 0)[2]) << x;
    auto sphere_change = [&](const atl::image::Image &im) {
        double sum = 0;
        for (uint32_t y = 22; y <= 38; ++y)
            for (uint32_t x = 40; x <= 56; ++x) sum += std::abs(im.at(x, y)[0] - sharp.at(x, y)[0]);
        return sum;
    };
    EXPECT_GT(sphere_change(a), 2.0 * sphere_change(b));
}

// A sharp near half (orange) beside a blurred far half (blue): the far pixels next to the edge
// must not take the orange of the sharp foreground, and the sharp pixels stay sharp.
TEST(DofGLTest, NoBleedingAcrossADepthEdge) {
    for (const auto &variant : k_variants) {
        auto host = pattern_host(with({"org.atoll.test.dof_pattern.pattern=step", "dof.mode=thin_lens",
                                       "dof.aperture_mm=2000", "dof.sigma=6", "dof.focus_distance=0.9991"},
                                      variant),
                                 64, 16);
        const auto im = post(*host);
        const auto sharp = sharp_of(*host);
        for (uint32_t y = 0; y < 16; ++y) {
            for (uint32_t x = 33; x < 40; ++x)
                EXPECT_LT(im.at(x, y)[0], 0.02f) << "orange bled into the blurred background at x " << x << " ("
                                                 << variant[0] << ", " << variant[1] << ")";
            for (uint32_t x = 0; x < 31; ++x)
                EXPECT_EQ(im.at(x, y)[0], sharp.at(x, y)[0]) << "the sharp foreground changed at x " << x;
        }
        // The far half is blurred (the mask keeps its own colour): not orange, still blue.
        EXPECT_GT(im.at(36, 8)[2], 0.95f);
    }
}

TEST(DofGLTest, DisabledOrAbsentItsPassesAndTexturesDoNotExist) {
    auto host = scene_host();
    const auto on = host->render_frame(0.0, 0);
    const auto live_on = host->compiled_graph().live_resources;
    EXPECT_NE(std::find(live_on.begin(), live_on.end(), "dof.blur"), live_on.end());
    auto off_host = scene_host();
    off_host->set_enabled("org.atoll.dof", false);
    const auto off = off_host->render_frame(0.0, 0);
    for (const auto &n : names(off)) EXPECT_NE(n.rfind("dof.", 0), 0u) << n;
    for (const auto &r : off_host->compiled_graph().live_resources) {
        EXPECT_NE(r.rfind("dof.", 0), 0u) << r;
        EXPECT_NE(r, "post.color");
    }
    EXPECT_LT(off.transient_bytes, on.transient_bytes);
    EXPECT_EQ(off_host->output_resource(), "display.color"); // the tone mapper reads scene.color instead
    // Half resolution: only the half passes and textures.
    host->apply_assignment("dof.resolution=half");
    const auto half = host->render_frame(0.0, 2);
    const auto n = names(half);
    EXPECT_NE(std::find(n.begin(), n.end(), "dof.half_h"), n.end());
    EXPECT_NE(std::find(n.begin(), n.end(), "dof.half_prepare"), n.end());
    EXPECT_EQ(std::find(n.begin(), n.end(), "dof.blur_h"), n.end());
    EXPECT_EQ(std::find(n.begin(), n.end(), "dof.coc"), n.end()) << "the full-size coc is the full blur's";
    const auto full = names(on);
    EXPECT_NE(std::find(full.begin(), full.end(), "dof.coc"), full.end());
    EXPECT_EQ(std::find(full.begin(), full.end(), "dof.half_prepare"), full.end());
}

// dof.half_prepare brings the full-size inputs down once: each half-size texel's colour is the
// mean of the 2x2 pixels under it (to RGBA16F rounding) and its coc is, exactly, dof.coc at the
// pixel the half blur's taps read (GL (2i + 1, 2j + 1)), whose depth is also the colour's alpha.
TEST(DofGLTest, HalfResolutionInputsAreTheFullSizeOnesBroughtDown) {
    auto host = scene_host({"dof.resolution=full"});
    const auto sharp = sharp_of(*host);
    const auto coc = read(*host, "dof.coc");
    host->apply_assignment("dof.resolution=half");
    const auto colour = read(*host, "dof.half_color");
    const auto half_coc = read(*host, "dof.half_coc");
    ASSERT_EQ(colour.width * 2, sharp.width);
    ASSERT_EQ(colour.height * 2, sharp.height);
    // Images are top row first; GL counts rows from the bottom.
    auto gl = [](const atl::image::Image &im, uint32_t x, uint32_t y) { return im.at(x, im.height - 1 - y); };
    size_t checked = 0, blurred = 0;
    for (uint32_t j = 0; j < colour.height; ++j)
        for (uint32_t i = 0; i < colour.width; ++i) {
            for (int c = 0; c < 3; ++c) {
                const float mean = 0.25f * (gl(sharp, 2 * i, 2 * j)[c] + gl(sharp, 2 * i + 1, 2 * j)[c] +
                                            gl(sharp, 2 * i, 2 * j + 1)[c] + gl(sharp, 2 * i + 1, 2 * j + 1)[c]);
                ASSERT_NEAR(gl(colour, i, j)[c], mean, 2e-3f * std::max(1.0f, std::abs(mean))) << i << ", " << j;
            }
            for (int c = 0; c < 2; ++c)
                ASSERT_EQ(gl(half_coc, i, j)[c], gl(coc, 2 * i + 1, 2 * j + 1)[c])
                    << i << ", " << j << " channel " << c;
            // The colour's alpha is that pixel's depth too, for the thin lens's one-fetch taps.
            ASSERT_EQ(gl(colour, i, j)[3], gl(half_coc, i, j)[0]) << i << ", " << j;
            blurred += gl(half_coc, i, j)[1] > 0.5f;
            ++checked;
        }
    EXPECT_EQ(checked, size_t(160) * 90);
    EXPECT_GT(blurred, checked / 10) << "the scene should blur a good part of the frame";
}

TEST(DofGLTest, HalfResolutionAndBilinearTapsAgainstTheFullBlur) {
    for (const char *mode : {"dof.mode=seed", "dof.mode=thin_lens"}) {
        auto host = scene_host({mode});
        const auto full = post(*host);
        host->apply_assignment("dof.taps=bilinear");
        const auto bilinear = post(*host, 0.0, 1);
        host->apply_assignment("dof.taps=discrete");
        host->apply_assignment("dof.resolution=half");
        const auto half = post(*host, 0.0, 2);
        const auto eb = atl::metrics::compare(bilinear, full, 1.0), eh = atl::metrics::compare(half, full, 1.0);
        std::printf("%s: bilinear PSNR %.2f dB SSIM %.5f; half PSNR %.2f dB SSIM %.5f\n", mode, eb.psnr, eb.ssim,
                    eh.psnr, eh.ssim);
        EXPECT_GT(eb.psnr, 35.0) << mode;
        EXPECT_GT(eh.psnr, 28.0) << mode;
    }
}

// Autofocus on a step (near half 0.9991 m, far half 90.9 m): with autofocus_time 0 it equals
// focusing there by hand; with a time constant it eases, so 0.1 s after the point moves to the
// near half the near edge is still blurred, and after 100 time constants it has arrived.
TEST(DofGLTest, AutofocusEasesTowardsTheDepthUnderThePoint) {
    const std::vector<std::string> step = {"org.atoll.test.dof_pattern.pattern=step", "dof.mode=thin_lens",
                                           "dof.aperture_mm=2000", "dof.sigma=6"};
    const auto base = with(step, {"dof.autofocus=true", "dof.focus_u=0.75"});
    auto manual = pattern_host(with(step, {"dof.focus_distance=90.9"}));
    auto instant = pattern_host(with(base, {"dof.autofocus_time=0"}));
    EXPECT_EQ(post(*instant).pixels, post(*manual).pixels) << "autofocus on the far half equals focusing there by hand";
    auto eased = pattern_host(with(base, {"dof.autofocus_time=1"}));
    post(*eased, 0.0, 0);
    eased->apply_assignment("dof.focus_u=0.25");
    instant->apply_assignment("dof.focus_u=0.25");
    const auto jumped = post(*instant, 0.1, 1);
    const auto moving = post(*eased, 0.1, 1);
    EXPECT_GT(differing(jumped, moving, 0.01f), 10u) << "after 0.1 s of a 1 s time constant focus is still moving";
    // Arrived, to the float rounding of the easing (a sharp tap's mask moves by 1e-6).
    EXPECT_EQ(differing(post(*eased, 100.0, 2), post(*instant, 100.0, 2), 1e-3f), 0u) << "after 100 time constants";
}

// The thin lens against an accumulation of pinhole cameras across the aperture (the normal
// scene path, dof disabled): closer to it than the sharp image, at every variant.
TEST(DofGLTest, ThinLensApproachesTheAccumulationReference) {
    auto host = scene_host({}, 160, 90);
    const auto reference = accumulation_reference(*host, 0.4f, 10.0f, 64);
    const auto sharp = sharp_of(*host);
    const auto es = atl::metrics::compare(sharp, reference, 1.0);
    for (const auto &variant : k_variants) {
        for (const auto &a : variant) host->apply_assignment(a);
        const auto e = atl::metrics::compare(post(*host, 0.0, 101), reference, 1.0);
        std::printf("%s %s: PSNR %.2f dB SSIM %.4f (sharp image: %.2f dB, %.4f)\n", variant[0].c_str(),
                    variant[1].c_str(), e.psnr, e.ssim, es.psnr, es.ssim);
        EXPECT_GT(e.psnr, es.psnr + 1.0) << variant[0] << " " << variant[1];
        EXPECT_GT(e.ssim, es.ssim) << variant[0] << " " << variant[1];
    }
}

namespace {
// Bit-exact on llvmpipe run to run; below the smallest mutation that must fail (see below).
constexpr float k_golden_max = 6.0f;
constexpr double k_golden_mean = 0.1;
const fs::path k_golden = "plugins/dof/tests/golden/dof.png";
atl::image::Image golden_frame(const std::vector<std::string> &assignments = {}) {
    auto host = scene_host(assignments);
    return post(*host);
}
} // namespace

TEST(DofGLTest, MatchesGoldenImage) {
    const auto r = compare_golden(golden_frame(), source_dir() / k_golden, k_golden_max, k_golden_mean);
    std::printf("%s\n", r.message.c_str());
    EXPECT_TRUE(r.pass) << r.message;
}

TEST(DofGLTest, GoldenFailsWhenTheFeatureBreaks) {
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) GTEST_SKIP();
    const std::vector<std::string> mutations = {
        "dof.aperture_mm=0",     // no depth of field
        "dof.aperture_mm=300",   // a smaller aperture
        "dof.focus_distance=12", // focus moved behind the sphere
        "dof.mode=seed",         // the other technique
        "dof.sigma=2",           // a lower blur limit (the near sphere reaches sigma 2.6 here)
        "dof.resolution=half",   // the variant is not the reference
    };
    for (const auto &m : mutations) {
        const auto r = compare_golden(golden_frame({m}), source_dir() / k_golden, k_golden_max, k_golden_mean, true);
        std::printf("mutation %s: %s\n", m.c_str(), r.message.c_str());
        EXPECT_FALSE(r.pass) << m << " still matches the golden: " << r.message;
    }
}

// The README's error table (plugins/dof/README.md), every mode and setting against the
// accumulation reference, as the order it shows: every thin-lens setting much closer to the
// reference than the sharp image; bilinear taps the discrete ones' equal; half resolution costs
// a little; the seed's blend costs more, and more again focused on the sky or at half resolution.
// By default at 160x90 with 64 cameras (where the seed's sigma, in pixels, blurs more than the
// sharp image misses); ATOLL_DOF_NUMBERS=1: the README's 320x180 and 256 cameras (a minute).
TEST(DofGLTest, EveryTableRowAgainstTheAccumulationReference) {
    const bool full = std::getenv("ATOLL_DOF_NUMBERS") != nullptr;
    const uint32_t w = full ? 320 : 160, h = full ? 180 : 90;
    auto host = scene_host({}, w, h);
    const auto reference = accumulation_reference(*host, 0.4f, 10.0f, full ? 256 : 64);
    const auto sharp = atl::metrics::compare(sharp_of(*host), reference, 1.0);
    struct Row {
        std::vector<std::string> assignments;
        atl::metrics::Comparison e;
    };
    std::vector<Row> rows = {
        {{"dof.aperture_mm=0"}, {}},
        {{}, {}},
        {{"dof.taps=bilinear"}, {}},
        {{"dof.resolution=half"}, {}},
        {{"dof.resolution=half", "dof.taps=bilinear"}, {}},
        {{"dof.sigma=1.5"}, {}},
        {{"dof.mode=seed", "dof.sigma=2.6"}, {}},
        {{"dof.mode=seed", "dof.sigma=2.6", "dof.focus_v=1"}, {}},
        {{"dof.mode=seed", "dof.sigma=2.6", "dof.resolution=half"}, {}},
        {{"dof.autofocus=true", "dof.autofocus_time=0"}, {}},
    };
    std::printf("%ux%u, the sharp image: %.2f dB, SSIM %.4f\n| setting | PSNR dB | SSIM |\n", w, h, sharp.psnr,
                sharp.ssim);
    for (auto &row : rows) {
        auto h_row = scene_host(row.assignments, w, h);
        const auto image = post(*h_row);
        ASSERT_EQ(non_finite(image), 0u);
        row.e = atl::metrics::compare(image, reference, 1.0);
        std::string label;
        for (const auto &a : row.assignments) label += (label.empty() ? "" : " ") + a;
        std::printf("| %s | %.2f | %.4f |\n", label.empty() ? "defaults" : label.c_str(), row.e.psnr, row.e.ssim);
    }
    const auto &none = rows[0].e, &defaults = rows[1].e, &bilinear = rows[2].e, &half = rows[3].e,
               &half_bilinear = rows[4].e, &small_cap = rows[5].e, &seed = rows[6].e, &seed_sky = rows[7].e,
               &seed_half = rows[8].e, &autofocus = rows[9].e;
    EXPECT_NEAR(none.psnr, sharp.psnr, 0.05) << "aperture 0 is the sharp image";
    for (size_t thin_lens : {1, 2, 3, 4, 5, 9}) {
        EXPECT_GT(rows[thin_lens].e.psnr, sharp.psnr + 3.0) << "row " << thin_lens;
        EXPECT_GT(rows[thin_lens].e.ssim, sharp.ssim) << "row " << thin_lens;
    }
    EXPECT_NEAR(bilinear.psnr, defaults.psnr, 0.1);
    EXPECT_NEAR(half_bilinear.psnr, half.psnr, 0.1);
    EXPECT_LT(half.psnr, defaults.psnr);
    EXPECT_GT(half.psnr, defaults.psnr - 2.5);
    // The cap binds only where the blur is wide in pixels: at 320x180, not at 160x90.
    if (full) {
        EXPECT_LT(small_cap.psnr, defaults.psnr);
    }
    EXPECT_LT(seed.psnr, defaults.psnr - 1.0) << "the seed's blend against the thin lens";
    EXPECT_LT(seed_sky.psnr, seed.psnr) << "the seed focused on the sky against at the centre";
    EXPECT_LT(seed_half.psnr, seed.psnr);
    EXPECT_GT(autofocus.psnr, defaults.psnr - 1.5);
}
