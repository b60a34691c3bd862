// The harness's data without GL: CSV tables, number format, spreads, --knob parsing, the
// cartesian product of settings, and stress catalogues (including the ones the repository ships).
#include "metrics/harness.hpp"
#include "metrics/table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace m = atl::metrics;

namespace {
std::string read_file(const std::string &path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

template <class F>
std::string error_of(F &&f) {
    try {
        f();
    } catch (const std::exception &e) {
        return e.what();
    }
    return "(no exception)";
}
} // namespace

TEST(HarnessTest, CsvRoundTripQuotesWhatNeedsIt) {
    m::Table t;
    t.header = {"label", "rmse"};
    t.rows = {{"a=1 b=2", "0.5"}, {"has,comma", "1"}, {"say \"hi\"", "2"}, {"two\nlines", "nan"}};
    const std::string csv = m::to_csv(t);
    EXPECT_EQ(csv, "label,rmse\na=1 b=2,0.5\n\"has,comma\",1\n\"say \"\"hi\"\"\",2\n\"two\nlines\",nan\n");
    const auto back = m::parse_csv(csv);
    EXPECT_EQ(back.header, t.header);
    EXPECT_EQ(back.rows, t.rows);
    EXPECT_EQ(back.at(1, "label"), "has,comma");
    EXPECT_EQ(m::parse_csv("a,b\r\n1,2\r\n").rows, (std::vector<std::vector<std::string>>{{"1", "2"}}));
}

TEST(HarnessTest, CsvErrorsNameTheLine) {
    EXPECT_NE(error_of([] { m::parse_csv("a,b\n1,2\n3\n"); }).find("CSV line 3: 1 fields, but the header has 2"),
              std::string::npos);
    EXPECT_NE(error_of([] { m::parse_csv("a,b\n\"1,2\n"); }).find("line 2: a quoted field is never closed"),
              std::string::npos);
    m::Table t;
    t.header = {"gpu_ms_median", "rmse"};
    EXPECT_NE(error_of([&] { t.column("ssim"); }).find("the columns are: gpu_ms_median, rmse"), std::string::npos);
}

TEST(HarnessTest, NumbersReadBackByStrtod) {
    EXPECT_EQ(m::format_number(0.1), "0.1");
    EXPECT_EQ(m::format_number(1234567.0), "1.23457e+06");
    EXPECT_EQ(m::format_number(std::numeric_limits<double>::infinity()), "inf");
    EXPECT_EQ(m::format_number(-std::numeric_limits<double>::infinity()), "-inf");
    EXPECT_EQ(m::format_number(std::nan("")), "nan");
    EXPECT_TRUE(std::isinf(std::strtod(m::format_number(INFINITY).c_str(), nullptr)));
}

TEST(HarnessTest, SpreadMedianMinMax) {
    auto s = m::spread({5, 1, 3});
    EXPECT_EQ(s.median, 3);
    EXPECT_EQ(s.min, 1);
    EXPECT_EQ(s.max, 5);
    EXPECT_EQ(m::spread({4, 1, 2, 10}).median, 3); // mean of the middle two
    EXPECT_TRUE(std::isnan(m::spread({}).median));
}

TEST(HarnessTest, KnobSpecs) {
    auto k = m::parse_knob("sky.resolution_scale=0.5, ref:1 ,0.25");
    EXPECT_EQ(k.plugin, "sky");
    EXPECT_EQ(k.param, "resolution_scale");
    EXPECT_EQ(k.values, (std::vector<std::string>{"0.5", "1", "0.25"}));
    ASSERT_TRUE(k.reference);
    EXPECT_EQ(*k.reference, 1u);
    k = m::parse_knob("org.atoll.test.harness.levels=1,2");
    EXPECT_EQ(k.plugin, "org.atoll.test.harness");
    EXPECT_EQ(k.param, "levels");
    EXPECT_FALSE(k.reference);
    for (const char *bad : {"sky.scale", "scale=1,2", ".scale=1", "sky.=1", "sky.scale=", "sky.scale=1,,2",
                            "sky.scale=ref:1,ref:2", "sky.scale=1,1"})
        EXPECT_THROW(m::parse_knob(bad), m::HarnessError) << bad;
    EXPECT_NE(error_of([] { m::parse_knob("sky.s=ref:1,ref:2"); }).find("more than one value is marked ref:"),
              std::string::npos);
}

TEST(HarnessTest, CartesianLastAxisFastest) {
    const std::vector<std::vector<size_t>> expected = {{0, 0}, {0, 1}, {0, 2}, {1, 0}, {1, 1}, {1, 2}};
    EXPECT_EQ(m::cartesian({2, 3}), expected);
    EXPECT_EQ(m::cartesian({}), (std::vector<std::vector<size_t>>{{}}));
    EXPECT_TRUE(m::cartesian({2, 0}).empty());
}

TEST(HarnessTest, StressFileDefaultsAndOverrides) {
    atl::scene::Camera base;
    base.position = {1, 2, 3};
    const auto cases = m::parse_stress_file(R"({
      "atoll_stress": 1, "bound": 8, "_note": "free",
      "cases": [
        {"name": "plain"},
        {"name": "tight", "bound": 0.5, "set": {"exposure": 2, "other.gain": 1}, "size": [3, 2],
         "camera": {"target": [0, 9, 0], "fov_y_degrees": 10}},
        {"name": "refused", "set": {"exposure": 99}, "expect": "reject", "message": "outside"}
      ]})",
                                            "x/stress.json", "org.atoll.sky", base);
    ASSERT_EQ(cases.size(), 3u);
    EXPECT_EQ(cases[0].full_name(), "org.atoll.sky.plain");
    EXPECT_EQ(cases[0].bound, 8);
    EXPECT_FALSE(cases[0].expect_reject);
    EXPECT_FALSE(cases[0].camera);
    EXPECT_EQ(cases[1].bound, 0.5);
    EXPECT_EQ(cases[1].set["other.gain"], 1);
    EXPECT_EQ(*cases[1].size, (std::pair<uint32_t, uint32_t>{3, 2}));
    ASSERT_TRUE(cases[1].camera);
    EXPECT_EQ(cases[1].camera->position, base.position); // laid over the scene's camera
    EXPECT_EQ(cases[1].camera->target[1], 9.0f);
    EXPECT_EQ(cases[1].camera->fov_y_degrees, 10.0f);
    EXPECT_TRUE(cases[2].expect_reject);
    EXPECT_EQ(cases[2].message, "outside");
}

TEST(HarnessTest, StressFileErrorsNameFileCaseAndFix) {
    auto err = [](const std::string &text) {
        return error_of([&] { m::parse_stress_file(text, "p/stress.json", "sky", {}); });
    };
    EXPECT_NE(err("{").find("p/stress.json: not valid JSON"), std::string::npos);
    EXPECT_NE(err(R"({"atoll_stress": 1, "cases": []})").find("\"bound\" is missing"), std::string::npos);
    EXPECT_NE(err(R"({"atoll_stress": 2, "bound": 1, "cases": []})").find("\"atoll_stress\": 1"), std::string::npos);
    EXPECT_NE(err(R"({"atoll_stress": 1, "bound": 1, "cases": [{"name": "a", "sett": {}}]})")
                  .find("cases[0] (a): unknown key 'sett'"),
              std::string::npos);
    EXPECT_NE(err(R"({"atoll_stress": 1, "bound": 1, "cases": [{"name": "a", "expect": "reject"}]})")
                  .find("needs a \"message\""),
              std::string::npos);
    EXPECT_NE(err(R"({"atoll_stress": 1, "bound": 1, "cases": [{"name": "a"}, {"name": "a"}]})")
                  .find("cases[1] (a): a second case of this name"),
              std::string::npos);
    EXPECT_NE(err(R"({"atoll_stress": 1, "bound": 1, "cases": [{"name": "a", "size": [0, 2]}]})")
                  .find("\"size\" must be [width, height]"),
              std::string::npos);
    EXPECT_NE(err(R"({"atoll_stress": 1, "bound": 1, "cases": [{"name": "a", "camera": {"eye": [0, 0, 0]}}]})")
                  .find("camera.eye: unknown"),
              std::string::npos);
    EXPECT_NE(err(R"({"atoll_stress": 1, "bound": 1, "cases": [{"name": "Bad"}]})").find("[a-z][a-z0-9_]*"),
              std::string::npos);
}

TEST(HarnessTest, ShippedStressFilesParse) {
    for (const char *file : {"/plugins/sky/stress.json", "/tests/plugins/harness_stress.json"}) {
        const std::string path = std::string(ATOLL_SOURCE_DIR) + file;
        const auto cases = m::parse_stress_file(read_file(path), path, "x", {});
        EXPECT_GE(cases.size(), 5u) << path;
    }
}

TEST(HarnessTest, StressMotionParsesAndInterpolates) {
    atl::scene::Camera base;
    base.target = {0, 1, 0};
    const auto cases = m::parse_stress_file(R"({"atoll_stress": 1, "bound": 10, "cases": [
        {"name": "moving", "motion": {"frames": 5, "time_step": 0.5, "max_jump": 0.1,
          "from": {"set": {"gain": 0, "levels": 2}, "every": {"light": {"direction": [0, 1, 0]}}, "camera": {"position": [0, 0, 10]}},
          "to": {"set": {"gain": 4, "levels": 6}, "every": {"light": {"direction": [1, 0, 0]}}, "camera": {"position": [0, 0, 2]}}}}]})",
                                            "p/stress.json", "sky", base);
    ASSERT_EQ(cases.size(), 1u);
    const auto &mo = cases[0].motion;
    EXPECT_EQ(mo.frames, 5u);
    EXPECT_EQ(mo.time_step, 0.5);
    EXPECT_EQ(mo.max_jump, 0.1);
    const auto mid = m::lerp_json(mo.from_set, mo.to_set, 0.25);
    EXPECT_DOUBLE_EQ(mid["gain"].get<double>(), 1.0);
    EXPECT_TRUE(mid["levels"].is_number_integer()) << "integers stay integers";
    EXPECT_EQ(mid["levels"].get<int>(), 3);
    const auto dir = m::lerp_json(mo.from_every, mo.to_every, 0.5)["light"]["direction"];
    EXPECT_DOUBLE_EQ(dir[0].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(dir[1].get<double>(), 0.5);
    ASSERT_TRUE(mo.from_camera && mo.to_camera);
    const auto cam = m::lerp_camera(*mo.from_camera, *mo.to_camera, 0.5);
    EXPECT_FLOAT_EQ(cam.position[2], 6.0f);
    EXPECT_FLOAT_EQ(cam.target[1], 1.0f) << "the ends lie over the case's camera";
    EXPECT_EQ(m::lerp_json(mo.from_set, mo.to_set, 1.0), mo.to_set);

    auto error = [](const std::string &motion) {
        return error_of([&] {
            m::parse_stress_file(R"({"atoll_stress": 1, "bound": 10, "cases": [{"name": "c", "motion": )" + motion +
                                     "}]}",
                                 "p/stress.json", "sky", {});
        });
    };
    EXPECT_NE(
        error(R"({"frames": 1, "max_jump": 1, "from": {}, "to": {}})").find("frames must be a whole number in 2..1000"),
        std::string::npos);
    EXPECT_NE(error(R"({"frames": 3, "from": {}, "to": {}})").find("max_jump is missing"), std::string::npos);
    EXPECT_NE(error(R"({"frames": 3, "max_jump": 1, "from": {"set": {"a": 1}}, "to": {"set": {"b": 1}}})")
                  .find("\"a\" is in \"from\" but not in \"to\""),
              std::string::npos);
    EXPECT_NE(error(R"({"frames": 3, "max_jump": 1, "from": {"set": {"a": [1, 2]}}, "to": {"set": {"a": [1]}}})")
                  .find("give both ends the same keys"),
              std::string::npos);
    EXPECT_NE(error(R"({"frames": 3, "max_jump": 1, "from": {"add": {}}, "to": {"add": {}}})")
                  .find("known: set, every, camera"),
              std::string::npos);
    EXPECT_NE(error(R"({"frames": 3, "max_jump": 1, "from": {}, "to": {}, "speed": 2})").find("unknown key 'speed'"),
              std::string::npos);
}
