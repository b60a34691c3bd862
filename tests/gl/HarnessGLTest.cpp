// atoll sweep, bench and stress as users run them: the built binary on scenes/sky.json and on
// the harness test plugin, whose flat grey has errors known in closed form.
#include "gl_test_support.hpp"

#include "image/image.hpp"
#include "metrics/table.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {
// A fresh folder per test, removed afterwards.
class TempDir {
public:
    explicit TempDir(const std::string &name)
        : path_(fs::temp_directory_path() / ("atoll-harness-" + std::to_string(getpid()) + "-" + name)) {
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() { fs::remove_all(path_); }
    const fs::path &path() const { return path_; }
    std::string operator/(const std::string &f) const { return (path_ / f).string(); }

private:
    fs::path path_;
};

std::string read_file(const fs::path &p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

double number(const atl::metrics::Table &t, size_t row, const std::string &column) {
    return std::strtod(t.at(row, column).c_str(), nullptr);
}

std::string sky() { return (source_dir() / "scenes/sky.json").string(); }

// A scene of the harness test plugin alone, and the flag that finds it.
std::string harness_scene(const TempDir &dir) {
    const std::string path = dir / "harness.json";
    std::ofstream(path) << R"({"atoll_scene": 1, "output": {"width": 24, "height": 16},
                             "plugins": {"org.atoll.test.harness": {}}})";
    return path + " --plugin-dir " + test_plugin_dir().string();
}

size_t count(const std::string &text, const std::string &what) {
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}
} // namespace

TEST(HarnessGLTest, SweepSkyWritesCsvAndPlot) {
    TempDir dir("sweep-sky");
    // The sky's resolution knob at its declared values; its environment knobs change nothing in
    // the sky alone (nothing reads the environment), so they are left at their references.
    const auto r = run_atoll("sweep " + sky() + " -o " + dir.path().string() +
                             " --size 96x54 --frames 3 --knob sky.resolution_scale=ref:1,0.5,0.25,0.125,0.0625");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto t = atl::metrics::parse_csv(read_file(dir.path() / "sweep.csv"));
    ASSERT_EQ(t.rows.size(), 5u) << r.output; // the reference and the 4 declared sweep values
    for (const char *c :
         {"sky.resolution_scale", "label", "reference", "frames", "gpu_ms_median", "gpu_ms_min", "gpu_ms_max",
          "cpu_ms_median", "frame_ms_median", "rmse", "psnr_db", "ssim", "flip", "nan_pixels", "inf_pixels", "pareto",
          "sky.gradient:gpu_ms_median", "sky.gradient:cpu_ms_max"})
        EXPECT_NO_THROW(t.column(c)) << c;
    EXPECT_EQ(t.at(0, "sky.resolution_scale"), "1");
    EXPECT_EQ(t.at(0, "reference"), "1");
    EXPECT_EQ(number(t, 0, "rmse"), 0.0);
    EXPECT_EQ(t.at(0, "psnr_db"), "inf");
    EXPECT_EQ(number(t, 0, "ssim"), 1.0);
    EXPECT_EQ(number(t, 0, "flip"), 0.0);
    EXPECT_EQ(t.at(0, "pareto"), "1"); // error 0 and nothing else has error 0
    double previous = 0;
    for (size_t k = 0; k < t.rows.size(); ++k) {
        EXPECT_EQ(t.at(k, "width"), "96");
        EXPECT_EQ(t.at(k, "frames"), "3");
        EXPECT_EQ(t.at(k, "nan_pixels"), "0");
        EXPECT_GT(number(t, k, "frame_ms_median"), 0.0);
        EXPECT_LE(number(t, k, "gpu_ms_min"), number(t, k, "gpu_ms_median"));
        EXPECT_LE(number(t, k, "gpu_ms_median"), number(t, k, "gpu_ms_max"));
        if (k == 0) continue;
        EXPECT_EQ(t.at(k, "reference"), "0");
        // Shading at a lower resolution loses more of the horizon, never less.
        const double rmse = number(t, k, "rmse");
        EXPECT_GT(rmse, previous) << t.at(k, "label");
        // Sane, not tight: at 96x54 the lowest scale shades 6x3 texels (RMSE 0.07, SSIM 0.8).
        EXPECT_LT(rmse, 0.2) << t.at(k, "label");
        EXPECT_GT(number(t, k, "ssim"), 0.5);
        EXPECT_GT(number(t, k, "flip"), 0.0) << t.at(k, "label");
        EXPECT_LT(number(t, k, "flip"), 0.5) << t.at(k, "label");
        EXPECT_LT(number(t, k, "ssim"), 1.0);
        EXPECT_NEAR(number(t, k, "psnr_db"), 20 * std::log10(1.0 / rmse), 1e-3);
        previous = rmse;
    }
    const auto png = atl::image::read_image(dir / "sweep.png");
    EXPECT_GT(png.width, 100u);
    EXPECT_NE(read_file(dir.path() / "sweep.gp").find("Pareto set"), std::string::npos);
}

TEST(HarnessGLTest, SweepErrorsMatchClosedForm) {
    TempDir dir("sweep-analytic");
    // value 0.3 rounded to `levels` steps; RGBA16F holds these exactly (307/1024 = 1228 * 2^-12).
    const auto r = run_atoll("sweep " + harness_scene(dir) + " -o " + dir.path().string() +
                             " --frames 2 --no-plot --knob org.atoll.test.harness.levels=1,2,ref:1024,4");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("sweep.png"), std::string::npos) << r.output; // --no-plot
    const auto t = atl::metrics::parse_csv(read_file(dir.path() / "sweep.csv"));
    ASSERT_EQ(t.rows.size(), 4u) << r.output;
    const double ref = 307.0 / 1024.0, c1 = 1e-4;
    const std::map<std::string, double> grey = {{"1024", ref}, {"1", 0.0}, {"2", 0.5}, {"4", 0.25}};
    for (size_t k = 0; k < t.rows.size(); ++k) {
        const double q = grey.at(t.at(k, "test.harness.levels"));
        EXPECT_NEAR(number(t, k, "rmse"), std::abs(q - ref), 1e-6) << t.at(k, "label");
        EXPECT_NEAR(number(t, k, "ssim"), (2 * q * ref + c1) / (q * q + ref * ref + c1), 1e-6) << t.at(k, "label");
    }
    EXPECT_EQ(t.at(0, "label"), "reference");
    EXPECT_EQ(t.at(1, "label"), "levels=1");
}

TEST(HarnessGLTest, SweepCartesianNeedsReferenceForPlainParameters) {
    TempDir dir("sweep-cartesian");
    auto r = run_atoll("sweep " + harness_scene(dir) + " -o " + dir.path().string() +
                       " --frames 1 --no-plot --knob org.atoll.test.harness.value=0.5,1");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("not a declared quality knob"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("ref:"), std::string::npos) << r.output;
    r = run_atoll("sweep " + harness_scene(dir) + " -o " + dir.path().string() +
                  " --frames 1 --no-plot --knob org.atoll.test.harness.levels=ref:1024,2 "
                  "--knob org.atoll.test.harness.value=ref:0.3,1");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto t = atl::metrics::parse_csv(read_file(dir.path() / "sweep.csv"));
    ASSERT_EQ(t.rows.size(), 4u);
    std::vector<std::string> labels;
    for (size_t k = 0; k < t.rows.size(); ++k) labels.push_back(t.at(k, "label"));
    EXPECT_EQ(labels, (std::vector<std::string>{"reference", "value=1", "levels=2", "levels=2 value=1"}));
    EXPECT_NEAR(number(t, 3, "rmse"), 1.0 - 307.0 / 1024.0, 1e-6); // round(1 * 2) / 2 = 1
}

// A 3-shard sweep merged equals the single run in every column but the measured times.
TEST(HarnessGLTest, ShardedSweepMergesIntoTheSingleRun) {
    TempDir dir("sweep-shards");
    const std::string scene = harness_scene(dir),
                      args = " --frames 1 --no-plot --knob org.atoll.test.harness.levels=ref:1024,1,2,4,8,16,32";
    auto r = run_atoll("sweep " + scene + " -o " + (dir.path() / "whole").string() + args);
    ASSERT_EQ(r.status, 0) << r.output;
    std::string merge = "sweep --no-plot -o " + (dir.path() / "merged").string() + " --merge";
    for (int k = 1; k <= 3; ++k) {
        const auto out = dir.path() / ("shard" + std::to_string(k));
        r = run_atoll("sweep " + scene + " -o " + out.string() + args + " --shard " + std::to_string(k) + "/3");
        ASSERT_EQ(r.status, 0) << r.output;
        EXPECT_NE(r.output.find("shard " + std::to_string(k) + "/3"), std::string::npos) << r.output;
        merge += " " + out.string();
    }
    const auto shard2 = atl::metrics::parse_csv(read_file(dir.path() / "shard2" / "sweep.csv"));
    ASSERT_EQ(shard2.rows.size(), 2u); // settings 1 and 4 of 0..6; the reference only in shard 1
    EXPECT_EQ(shard2.at(0, "setting"), "1");
    EXPECT_EQ(shard2.at(1, "setting"), "4");

    r = run_atoll(merge);
    ASSERT_EQ(r.status, 0) << r.output;
    const auto whole = atl::metrics::parse_csv(read_file(dir.path() / "whole" / "sweep.csv"));
    const auto merged = atl::metrics::parse_csv(read_file(dir.path() / "merged" / "sweep.csv"));
    ASSERT_EQ(merged.rows.size(), 7u);
    for (size_t k = 0; k < whole.rows.size(); ++k)
        for (const char *c :
             {"test.harness.levels", "setting", "label", "reference", "rmse", "psnr_db", "ssim", "nan_pixels"})
            EXPECT_EQ(merged.at(k, c), whole.at(k, c)) << c << " of row " << k;

    r = run_atoll("sweep --no-plot -o " + (dir.path() / "partial").string() + " --merge " +
                  (dir.path() / "shard1").string() + " " + (dir.path() / "shard3").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("no row for setting(s) 1, 4"), std::string::npos) << r.output;
    r = run_atoll("sweep --no-plot -o " + (dir.path() / "twice").string() + " --merge " +
                  (dir.path() / "shard2").string() + " " + (dir.path() / "shard2").string());
    EXPECT_NE(r.output.find("setting 1 is in both"), std::string::npos) << r.output;
    EXPECT_EQ(run_atoll("sweep " + scene + " -o x" + args + " --shard 4/3").status, 2);
}

// In motion: frames at 0.1, 0.2, ..., 0.6 s; the harness brightens the frames timed within
// [0.25, 0.35), frame 3 alone, by `pop`. value=0.30004 rounds to the reference's grey
// (round(0.30004 * 1024) = 307), so it is a setting identical to the reference. Mutations this
// catches: frames not read back one by one (every figure 0), frames compared with the wrong
// reference frame or at the wrong times (the pop would miss frame 3, or show in the identical
// settings). That the reference's own motion cancels is TemporalMetricsTest's, on a moving pattern.
TEST(HarnessGLTest, SweepTemporalErrorIsZeroForTheReferenceAndGrowsWithAPop) {
    TempDir dir("sweep-temporal");
    const std::string h = "org.atoll.test.harness.";
    const auto r = run_atoll("sweep " + harness_scene(dir) + " -o " + dir.path().string() +
                             " --frames 6 --time-step 0.1 --no-plot --images --set " + h + "pop_start=0.25 --set " + h +
                             "pop_end=0.35 --knob " + h + "value=ref:0.3,0.30004 --knob " + h + "pop=ref:0,0.1,0.2");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto t = atl::metrics::parse_csv(read_file(dir.path() / "sweep.csv"));
    ASSERT_EQ(t.rows.size(), 6u) << r.output;
    for (size_t k = 0; k < t.rows.size(); ++k) {
        const std::string label = t.at(k, "label");
        const double pop = number(t, k, "test.harness.pop");
        EXPECT_EQ(number(t, k, "time_step"), 0.1);
        if (pop == 0) {
            // Identical to the reference in every frame: no temporal error at all.
            for (const char *c : {"temporal_mean", "temporal_p99", "max_jump", "flicker_share"})
                EXPECT_EQ(number(t, k, c), 0.0) << c << " of " << label;
            continue;
        }
        // Every pixel steps by pop into frame 3 and back out of it: 2 of the 5 steps.
        EXPECT_NEAR(number(t, k, "temporal_mean"), 2 * pop / 5, 1e-3) << label;
        EXPECT_NEAR(number(t, k, "temporal_p99"), pop, 1e-3) << label;
        EXPECT_NEAR(number(t, k, "max_jump"), pop, 1e-3) << label;
        const auto frame = t.at(k, "max_jump_frame");
        EXPECT_TRUE(frame == "3" || frame == "4") << label << ": " << frame;
        // Up then down at every pixel, once in the 4 triples of frames.
        EXPECT_NEAR(number(t, k, "flicker_share"), 0.25, 1e-9) << label;
        // The strip of frames around the jump, the setting's and the reference's.
        const std::string f = "-frame-" + frame + ".png";
        EXPECT_TRUE(fs::exists(dir.path() / "images" / ("setting-" + t.at(k, "setting") + f))) << label;
        EXPECT_TRUE(fs::exists(dir.path() / "images" / ("setting-0" + f))) << label;
    }
    // A larger pop scores higher.
    auto row = [&](const std::string &label) {
        for (size_t k = 0; k < t.rows.size(); ++k)
            if (t.at(k, "label") == label) return k;
        ADD_FAILURE() << "no row " << label;
        return size_t{0};
    };
    EXPECT_GT(number(t, row("pop=0.2"), "temporal_mean"), number(t, row("pop=0.1"), "temporal_mean"));
    EXPECT_GT(number(t, row("pop=0.2"), "max_jump"), number(t, row("pop=0.1"), "max_jump"));
    // Flicker needs three frames, and a flicker threshold needs frames in motion.
    EXPECT_EQ(run_atoll("sweep " + harness_scene(dir) + " -o " + dir.path().string() +
                        " --frames 2 --time-step 0.1 --no-plot")
                  .status,
              2);
    EXPECT_EQ(run_atoll("sweep " + harness_scene(dir) + " -o " + dir.path().string() +
                        " --frames 3 --flicker-threshold 0.1 --no-plot")
                  .status,
              2);
}

// Timing in rounds: the ratio and its interval are written per row with the rounds they took,
// and the Pareto set is computed from them. Times themselves are not asserted (noisy machines).
TEST(HarnessGLTest, SweepTimesSettingsInRoundsAgainstTheReference) {
    TempDir dir("sweep-rounds");
    auto r = run_atoll("sweep " + harness_scene(dir) + " -o " + dir.path().string() +
                       " --frames 1 --rounds 4 --no-plot --knob org.atoll.test.harness.levels=ref:1024,1,2");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto t = atl::metrics::parse_csv(read_file(dir.path() / "sweep.csv"));
    ASSERT_EQ(t.rows.size(), 3u);
    for (size_t k = 0; k < t.rows.size(); ++k) {
        EXPECT_EQ(t.at(k, "pareto_by"), "frame_ratio");
        EXPECT_EQ(t.at(k, "rounds"), "4");
        const double ratio = number(t, k, "frame_ratio");
        EXPECT_GT(ratio, 0.0);
        EXPECT_LE(number(t, k, "frame_ratio_low"), ratio);
        EXPECT_GE(number(t, k, "frame_ratio_high"), ratio);
    }
    EXPECT_EQ(t.at(0, "pareto"), "1") << "error 0, nothing else reaches it";
    EXPECT_NE(read_file(dir.path() / "sweep.gp").find("95% interval"), std::string::npos);
    EXPECT_EQ(run_atoll("sweep " + harness_scene(dir) + " -o " + dir.path().string() + " --rounds 1").status, 2);
}

TEST(HarnessGLTest, SweepNamesUnknownKnobsAndBadSyntax) {
    TempDir dir("sweep-errors");
    auto r = run_atoll("sweep " + sky() + " -o " + dir.path().string() + " --knob sky.samples=1,2");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("--knob sky.samples: the scene's plugins have no such parameter"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("sky.resolution_scale (sweeps 0.5,0.25,0.125,0.0625, reference 1)"), std::string::npos)
        << r.output;
    r = run_atoll("sweep " + sky() + " -o " + dir.path().string() + " --knob sky.resolution_scale=2");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("outside the range"), std::string::npos) << r.output;
    EXPECT_EQ(run_atoll("sweep " + sky() + " -o " + dir.path().string() + " --knob sky.resolution_scale").status, 2);
    EXPECT_EQ(run_atoll("sweep " + sky() + " --frames 2").status, 2); // no -o
    EXPECT_EQ(run_atoll("sweep " + sky() + " -o x --cost wall").status, 2);
    EXPECT_EQ(run_atoll("bench " + sky() + " --knob sky.resolution_scale=1").status, 2);
}

TEST(HarnessGLTest, SweepWithoutGnuplotStillWritesCsv) {
    TempDir dir("sweep-nognuplot");
    const auto r = run_atoll("sweep " + sky() + " -o " + dir.path().string() + " --size 32x18 --frames 1",
                             "PATH=" + (dir.path() / "empty").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("gnuplot is not on PATH"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--no-plot"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir.path() / "sweep.csv"));
    EXPECT_TRUE(fs::exists(dir.path() / "sweep.gp"));
    EXPECT_FALSE(fs::exists(dir.path() / "sweep.png"));
}

TEST(HarnessGLTest, BenchJsonAndTable) {
    auto r = run_atoll("bench " + sky() + " --frames 3 --size 64x36 --json");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["width"], 64);
    EXPECT_EQ(j["frames"], 3);
    ASSERT_EQ(j["passes"].size(), 1u);
    EXPECT_EQ(j["passes"][0]["name"], "sky.gradient");
    EXPECT_GE(j["passes"][0]["gpu_ms"]["median"].get<double>(), 0.0);
    // Nothing reads the sky's environment in the sky alone: its two passes are culled.
    EXPECT_EQ(j["culled"], nlohmann::json::parse(R"(["sky.environment", "sky.brdf"])"));
    EXPECT_GT(j["fps"].get<double>(), 0.0);
    EXPECT_EQ(j["peak_transient_bytes"], 64 * 36 * (8 + 4)); // scene.color RGBA16F + scene.depth DEPTH32F
    const double ratio = j["timer_queries"]["ratio"].get<double>();
    EXPECT_GT(ratio, 0.0);
    EXPECT_TRUE(std::isfinite(ratio));
    r = run_atoll("bench " + sky() + " --frames 2 --size 64x36");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char *text : {"sky.gradient", "passes culled: 2 (sky.environment, sky.brdf)", "frames per second",
                             "peak transient textures: 27648 bytes", "timer queries: frame"})
        EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
}

TEST(HarnessGLTest, StressCatchesPlantedNan) {
    TempDir dir("stress-nan");
    auto r = run_atoll("stress " + harness_scene(dir) + " --case planted_nan");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("FAIL  test.harness.planted_nan"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("nan 16  inf 0"), std::string::npos) << r.output; // the 4x4 poisoned block
    r = run_atoll("stress " + harness_scene(dir) + " --case test.harness.clean");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("PASS  test.harness.clean"), std::string::npos) << r.output;
}

TEST(HarnessGLTest, StressReportsEveryKindOfFailure) {
    TempDir dir("stress-all");
    const auto r = run_atoll("stress " + harness_scene(dir) + " --case all");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_EQ(count(r.output, "\nPASS  ") + r.output.starts_with("PASS  "), 3u) << r.output;
    for (const char *line :
         {"PASS  test.harness.clean", "PASS  test.harness.levels_zero", "PASS  test.harness.smooth_motion",
          "FAIL  test.harness.popping_in_motion", "FAIL  test.harness.planted_nan", "FAIL  test.harness.overflow",
          "FAIL  test.harness.over_bound", "FAIL  test.harness.wrongly_expects_reject"})
        EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
    EXPECT_NE(r.output.find("max|v| 29.96"), std::string::npos) << r.output; // 0.3 * 100 in half precision
    EXPECT_NE(r.output.find("accepted, but the case expects a refusal"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("frame 2 jumps from the one before by more than the bound"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("8 cases: 3 passed, 5 failed"), std::string::npos) << r.output;
}

TEST(HarnessGLTest, StressSkyCatalogue) {
    auto r = run_atoll("stress " + sky() + " --case all --size 48x27");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(" 0 failed"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("PASS  sky.brightest                        nan 0  inf 0  max|v| 4096"), std::string::npos)
        << r.output;
    r = run_atoll("stress " + sky() + " --case nothing");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("no stress case 'nothing'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("sky.looking_straight_up"), std::string::npos) << r.output;
    EXPECT_EQ(run_atoll("stress " + sky()).status, 2); // no --case
}

// atoll report: one page whose every linked file exists, with the sky's knob sweep (plot,
// rows, images of the reference and the Pareto set), its stress table and its pass.
TEST(HarnessGLTest, ReportIsOnePageWhoseLinksAllExist) {
    TempDir dir("report");
    const auto r = run_atoll("report " + sky() + " -o " + dir.path().string() + " --size 96x54 --frames 1");
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string html = read_file(dir.path() / "index.html");
    size_t links = 0;
    for (const std::string attr : {"src=\"", "href=\""})
        for (size_t at = html.find(attr); at != std::string::npos; at = html.find(attr, at + 1)) {
            const size_t start = at + attr.size(), end = html.find('"', start);
            const std::string target = html.substr(start, end - start);
            EXPECT_EQ(target.find("://"), std::string::npos) << target; // self-contained: no network
            EXPECT_TRUE(std::filesystem::is_regular_file(dir.path() / target)) << target;
            ++links;
        }
    for (const std::string tag : {"table", "section", "tr", "figure", "h3"}) {
        size_t open = 0, close = 0;
        for (size_t at = html.find("<" + tag); at != std::string::npos; at = html.find("<" + tag, at + 1))
            open += html[at + 1 + tag.size()] == '>' || html[at + 1 + tag.size()] == ' ';
        for (size_t at = html.find("</" + tag + ">"); at != std::string::npos; at = html.find("</" + tag + ">", at + 1))
            ++close;
        EXPECT_EQ(open, close) << "<" << tag << "> is not closed as often as it opens";
    }
    EXPECT_NE(html.find("sky.resolution_scale"), std::string::npos);
    EXPECT_NE(html.find("sweep-sky.resolution_scale/images/setting-0.png"), std::string::npos);
    EXPECT_NE(html.find("sky.gradient"), std::string::npos);
    // The scene, the frame graph, and per knob the sweep plot and one image per row that is the
    // reference or in the Pareto set; which rows are in it depends on timings, so the count
    // comes from each sweep's own table.
    size_t shown = 0;
    const char *const knobs[] = {"sky.resolution_scale", "sky.environment_size", "sky.environment_samples"};
    for (const std::string knob : knobs) {
        const auto cases = atl::metrics::parse_csv(read_file(dir.path() / ("sweep-" + knob) / "sweep.csv"));
        EXPECT_EQ(cases.rows.size(), 5u) << knob;
        size_t here = 0;
        for (size_t r = 0; r < cases.rows.size(); ++r)
            if (cases.at(r, "pareto") == "1" || cases.at(r, "reference") == "1") {
                ++here;
                EXPECT_NE(html.find("sweep-" + knob + "/images/setting-" + cases.at(r, "setting") + ".png"),
                          std::string::npos)
                    << knob << " row " << r;
            }
        EXPECT_GE(here, 1u) << knob;
        shown += here;
    }
    EXPECT_EQ(links, 2 + std::size(knobs) + shown);
    EXPECT_NE(html.find("<img class=\"graph\" src=\"graph.svg\""), std::string::npos);
    EXPECT_NE(html.find("Stress cases: 32 of 32 pass"), std::string::npos) << html.substr(0, 4000);
}

// atoll report --time-step: each knob's sweep in motion, with the temporal plot and the strip
// of frames around the worst jump. The harness pops by 0.4 in frame 3 before rounding, so at
// levels=1 the grey jumps from 0 to 1 where the reference's jumps by 0.4: the worst setting.
TEST(HarnessGLTest, ReportInMotionShowsTemporalErrorAndTheWorstJump) {
    TempDir dir("report-motion");
    const std::string h = "org.atoll.test.harness.";
    const auto r =
        run_atoll("report " + harness_scene(dir) + " -o " + dir.path().string() + " --frames 6 --time-step 0.1 --set " +
                  h + "pop=0.4 --set " + h + "pop_start=0.25 --set " + h + "pop_end=0.35");
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string html = read_file(dir.path() / "index.html");
    for (const std::string attr : {"src=\"", "href=\""})
        for (size_t at = html.find(attr); at != std::string::npos; at = html.find(attr, at + 1)) {
            const size_t start = at + attr.size(), end = html.find('"', start);
            EXPECT_TRUE(fs::is_regular_file(dir.path() / html.substr(start, end - start)))
                << html.substr(start, end - start);
        }
    const std::string sub = "sweep-test.harness.levels/";
    EXPECT_NE(html.find(sub + "temporal.png"), std::string::npos) << html;
    EXPECT_NE(html.find("<th>temporal mean</th>"), std::string::npos);
    EXPECT_NE(html.find("The largest one-frame jump: <code>levels=1</code>"), std::string::npos) << html;
    const auto t = atl::metrics::parse_csv(read_file(dir.path() / sub / "sweep.csv"));
    size_t worst = 0;
    for (size_t k = 0; k < t.rows.size(); ++k)
        if (t.at(k, "label") == "levels=1") worst = k;
    EXPECT_NEAR(number(t, worst, "max_jump"), 0.6, 2e-3);
    const std::string frame = t.at(worst, "max_jump_frame");
    EXPECT_NE(html.find(sub + "images/setting-" + t.at(worst, "setting") + "-frame-" + frame + ".png"),
              std::string::npos)
        << html;
    EXPECT_NE(html.find(sub + "images/setting-0-frame-" + frame + ".png"), std::string::npos) << html;
}
