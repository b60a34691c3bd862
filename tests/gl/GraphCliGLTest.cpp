// `atoll graph` as users run it, and renamed enum values that old scene files and --set still use.
#include "gl_test_support.hpp"

#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace atl::test;

namespace {
std::filesystem::path temp_path(const std::string &name) {
    return std::filesystem::temp_directory_path() / ("atoll-graph-" + std::to_string(getpid()) + "-" + name);
}

std::string read_text(const std::filesystem::path &path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

bool has(const std::string &text, const std::string &what) { return text.find(what) != std::string::npos; }
} // namespace

TEST(GraphCliGLTest, IslandDotShowsClustersEdgesAndTheCulledPass) {
    const auto out = temp_path("island.dot");
    const auto r = run_atoll("graph " + (source_dir() / "scenes/island.json").string() + " -o " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(has(r.output, "wrote " + out.string() + ": 17 passes run, 1 culled")) << r.output;
    const auto dot = read_text(out);
    ASSERT_EQ(dot.rfind("digraph frame_graph {", 0), 0u) << dot;
    for (const char *plugin : {"sky", "terrain", "lighting", "tessellation", "models", "water", "dof", "tonemap"})
        EXPECT_TRUE(has(dot, std::string("label=\"org.atoll.") + plugin + "\";")) << plugin << "\n" << dot;
    // On the island nothing live reads what terrain.normals writes, so it is culled.
    EXPECT_TRUE(
        has(dot, "\"p:terrain.normals\" [shape=box, label=\"terrain.normals\\nculled\", style=\"dashed,filled\""))
        << dot;
    EXPECT_TRUE(has(dot, "\"p:terrain.normals\" -> \"r:terrain.normals\" [color=\"gray60\"];")) << dot;
    EXPECT_TRUE(has(dot, "\"p:sky.gradient\" -> \"r:scene.color\";")) << dot;
    // The sky's environment, optionally read by the water.
    EXPECT_TRUE(has(dot, "\"p:sky.environment\" -> \"r:environment.specular\";")) << dot;
    EXPECT_TRUE(has(dot, "\"r:environment.specular\" -> \"p:water.draw\" [style=dotted];")) << dot;
    EXPECT_TRUE(has(dot, "\"r:scene.color\" -> \"p:tonemap.display\";")) << dot;
    EXPECT_TRUE(has(dot, "\"p:lighting.shadow\" -> \"r:shadow.maps\";")) << dot;
    EXPECT_TRUE(has(dot, "\"r:lights.data\" -> \"p:water.draw\" [style=dotted];")) << dot;
    EXPECT_TRUE(has(dot, "label=\"scene.color\\nRGBA16F 1280x720\"")) << dot;
    EXPECT_TRUE(has(dot, "label=\"display.color\\nRGBA8 1280x720\", peripheries=2];")) << dot;
    EXPECT_FALSE(has(dot, " ms\"")) << "no times without --bench\n" << dot;
    std::filesystem::remove(out);
}

TEST(GraphCliGLTest, BenchPutsEachLivePassTimeOnThePicture) {
    const auto out = temp_path("sky.dot");
    const auto r = run_atoll("graph " + (source_dir() / "scenes/sky.json").string() +
                             " --bench --frames 2 --size 32x16 -o " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const auto dot = read_text(out);
    EXPECT_TRUE(has(dot, "median wall ms of 2 frames")) << dot;
    const auto label = dot.find("label=\"#1 sky.gradient\\n");
    ASSERT_NE(label, std::string::npos) << dot;
    EXPECT_EQ(dot.substr(dot.find('"', label + 30) - 3, 3), " ms") << dot;
    EXPECT_TRUE(has(dot, "label=\"scene.color\\nRGBA16F 32x16\"")) << dot;
    std::filesystem::remove(out);
}

TEST(GraphCliGLTest, SvgThroughGraphvizOrAClearError) {
    const auto out = temp_path("sky.svg");
    const std::string args = "graph " + (source_dir() / "scenes/sky.json").string() + " --size 16x8 -o " + out.string();
    // The error comes first, before any rendering, when Graphviz's dot is not on PATH.
    const auto missing = run_atoll(args, "PATH=/nonexistent");
    EXPECT_EQ(missing.status, 1) << missing.output;
    EXPECT_TRUE(has(missing.output, "needs Graphviz's 'dot' program, which is not on PATH; install it (Debian: "
                                    "apt-get install graphviz) or write DOT text with -o graph.dot"))
        << missing.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    // CI installs graphviz (tools/install-deps.sh), so there the picture is drawn.
    const auto r = run_atoll(args);
    ASSERT_EQ(r.status, 0) << r.output;
    const auto svg = read_text(out);
    EXPECT_TRUE(has(svg, "<svg")) << svg.substr(0, 400);
    EXPECT_TRUE(has(svg, "sky.gradient")) << svg.substr(0, 400);
    std::filesystem::remove(out);
}

TEST(GraphCliGLTest, OutputMustBeDotOrSvg) {
    const auto r = run_atoll("graph " + (source_dir() / "scenes/sky.json").string() + " -o graph.png");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_TRUE(has(r.output, "-o takes a .dot file (Graphviz text) or an .svg file (drawn by Graphviz's dot), got "
                              "'graph.png'"))
        << r.output;
    EXPECT_TRUE(has(r.output, "atoll graph --help")) << r.output;
}

// "seed" is an alias of terrain.normal_method cross_products and of dof.mode depth_blend, and
// dof.seed_scale of dof.blend_scale: from a scene file and from --set each renders as what it
// stands for, to the pixel; another value renders differently, so no alias is silently ignored.
TEST(GraphCliGLTest, RenamedEnumValuesLoadFromSceneFilesAndSet) {
    const auto scene = temp_path("old-names.json");
    std::ofstream(scene) << R"({"atoll_scene": 1, "output": {"width": 64, "height": 32},
      "camera": {"position": [0, 20, 40], "target": [0, 0, 0]},
      "plugins": {"sky": {}, "terrain": {"params": {"heightmap": "analytic", "normal_stage": "fragment",
                                                    "height_scale": 16, "normal_method": "seed"}}}})";
    const auto old_name = temp_path("old.png"), new_name = temp_path("new.png"), other = temp_path("other.png");
    auto r = run_atoll("render " + scene.string() + " -o " + old_name.string());
    ASSERT_EQ(r.status, 0) << r.output;
    r = run_atoll("render " + scene.string() + " -o " + new_name.string() +
                  " --set terrain.normal_method=cross_products");
    ASSERT_EQ(r.status, 0) << r.output;
    r = run_atoll("render " + scene.string() + " -o " + other.string() + " --set terrain.normal_method=central_clamp");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(run_atoll("compare " + old_name.string() + " " + new_name.string()).status, 0);
    EXPECT_EQ(run_atoll("compare " + old_name.string() + " " + other.string()).status, 1);

    const auto dof = (source_dir() / "scenes/dof.json").string();
    r = run_atoll("render " + dof + " --size 64x36 -o " + old_name.string() + " --set dof.mode=seed");
    ASSERT_EQ(r.status, 0) << r.output;
    r = run_atoll("render " + dof + " --size 64x36 -o " + new_name.string() + " --set dof.mode=depth_blend");
    ASSERT_EQ(r.status, 0) << r.output;
    r = run_atoll("render " + dof + " --size 64x36 -o " + other.string() + " --set dof.mode=thin_lens");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(run_atoll("compare " + old_name.string() + " " + new_name.string()).status, 0);
    EXPECT_EQ(run_atoll("compare " + old_name.string() + " " + other.string()).status, 1);

    // dof.seed_scale is the former name of dof.blend_scale.
    const std::string blend = " --size 64x36 --set dof.mode=depth_blend --set dof.";
    ASSERT_EQ(run_atoll("render " + dof + " -o " + old_name.string() + blend + "seed_scale=40").status, 0);
    ASSERT_EQ(run_atoll("render " + dof + " -o " + new_name.string() + blend + "blend_scale=40").status, 0);
    ASSERT_EQ(run_atoll("render " + dof + " -o " + other.string() + blend + "blend_scale=2000").status, 0);
    EXPECT_EQ(run_atoll("compare " + old_name.string() + " " + new_name.string()).status, 0);
    EXPECT_EQ(run_atoll("compare " + old_name.string() + " " + other.string()).status, 1);

    // A mistaken value lists the current names only.
    r = run_atoll("render " + dof + " --size 8x8 -o " + other.string() + " --set dof.mode=sed");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_TRUE(has(r.output, "dof.mode: \"sed\" is not one of: depth_blend, thin_lens")) << r.output;
    for (const auto &p : {scene, old_name, new_name, other}) std::filesystem::remove(p);
}
