// The frame graph's DOT picture for a small graph: clusters, labels, edges, culling, times.
#include "graph/frame_graph_dot.hpp"

#include <gtest/gtest.h>

using namespace atl::graph;

namespace {

PassInfo pass(std::string name, std::string owner, std::vector<std::string> reads, std::vector<std::string> writes) {
    PassInfo p;
    p.name = std::move(name);
    p.owner = std::move(owner);
    p.reads = std::move(reads);
    p.writes = std::move(writes);
    return p;
}

ResourceInfo texture(std::string name, atoll_format format, uint32_t width = 0, uint32_t height = 0,
                     float scale = 1.0f) {
    ResourceInfo r;
    r.name = std::move(name);
    r.format = format;
    r.width = width;
    r.height = height;
    r.scale = scale;
    return r;
}

bool has(const std::string &dot, const std::string &what) { return dot.find(what) != std::string::npos; }

// sky and lit draw scene.color, lit reading a persistent shadow map; the debug view's pass
// writes what nobody reads and is culled; lit's optional read of lights.data has no producer.
struct Fixture {
    std::vector<PassInfo> passes;
    std::vector<ResourceInfo> resources;
    CompiledGraph graph;
    Fixture() {
        passes = {
            pass("sky.gradient", "org.atoll.sky", {}, {"scene.color"}),
            pass("terrain.shadow", "org.atoll.terrain", {}, {"shadow.map"}),
            pass("terrain.lit", "org.atoll.terrain", {"scene.color", "shadow.map"}, {"scene.color", "scene.depth"}),
            pass("debug.view", "org.atoll.debug", {"scene.depth"}, {"debug.half"})};
        passes[2].optional_reads = {"lights.data"};
        auto shadow = texture("shadow.map", ATOLL_FORMAT_DEPTH32F, 1024, 1024);
        shadow.persistent = true;
        shadow.layers = 2;
        resources = {texture("scene.color", ATOLL_FORMAT_RGBA16F), texture("scene.depth", ATOLL_FORMAT_DEPTH32F),
                     shadow, texture("debug.half", ATOLL_FORMAT_RGBA8, 0, 0, 0.5f)};
        graph = compile(passes, resources, {"scene.color"});
    }
};

} // namespace

TEST(FrameGraphDotTest, ClustersPassesByPluginInExecutionOrder) {
    Fixture f;
    const auto dot = frame_graph_dot(f.passes, f.resources, f.graph, {});
    EXPECT_EQ(dot.rfind("digraph frame_graph {", 0), 0u) << dot;
    EXPECT_EQ(dot.substr(dot.size() - 2), "}\n") << dot;
    for (const char *owner : {"org.atoll.sky", "org.atoll.terrain", "org.atoll.debug"})
        EXPECT_TRUE(has(dot, std::string("label=\"") + owner + "\";")) << owner << "\n" << dot;
    EXPECT_TRUE(has(dot, "subgraph cluster_1 {\n    label=\"org.atoll.terrain\";")) << dot;
    // Both terrain passes inside the terrain cluster, numbered by execution order.
    const auto terrain = dot.find("cluster_1"), debug = dot.find("cluster_2");
    EXPECT_LT(terrain, dot.find("\"p:terrain.shadow\" [shape=box, label=\"#"));
    EXPECT_LT(dot.find("\"p:terrain.lit\""), debug);
    EXPECT_TRUE(has(dot, "label=\"#1 sky.gradient\"") || has(dot, "label=\"#2 sky.gradient\"")) << dot;
    EXPECT_TRUE(has(dot, "label=\"#3 terrain.lit\"")) << dot;
}

TEST(FrameGraphDotTest, CulledPassAndWhatOnlyItTouchesAreGrey) {
    Fixture f;
    ASSERT_EQ(f.graph.culled, (std::vector<size_t>{3}));
    const auto dot = frame_graph_dot(f.passes, f.resources, f.graph, {});
    EXPECT_TRUE(has(dot, "\"p:debug.view\" [shape=box, label=\"debug.view\\nculled\", style=\"dashed,filled\"")) << dot;
    EXPECT_FALSE(has(dot, "\"p:terrain.lit\" [shape=box, label=\"#3 terrain.lit\", style=\"dashed")) << dot;
    EXPECT_TRUE(has(dot, "\"r:debug.half\" [shape=ellipse, label=\"debug.half\\nRGBA8 frame size x 0.5\", "
                         "style=dashed"))
        << dot;
    EXPECT_TRUE(has(dot, "\"p:debug.view\" -> \"r:debug.half\" [color=\"gray60\"];")) << dot;
    EXPECT_TRUE(has(dot, "\"r:scene.depth\" -> \"p:debug.view\" [color=\"gray60\"];")) << dot;
}

TEST(FrameGraphDotTest, ReadWriteAndModifyEdges) {
    Fixture f;
    const auto dot = frame_graph_dot(f.passes, f.resources, f.graph, {});
    EXPECT_TRUE(has(dot, "\"p:sky.gradient\" -> \"r:scene.color\";")) << dot;
    EXPECT_TRUE(has(dot, "\"r:shadow.map\" -> \"p:terrain.lit\";")) << dot;
    // A modification is both a read and a write.
    EXPECT_TRUE(has(dot, "\"r:scene.color\" -> \"p:terrain.lit\";")) << dot;
    EXPECT_TRUE(has(dot, "\"p:terrain.lit\" -> \"r:scene.color\";")) << dot;
    // An optional read nobody produces is no edge and no node.
    EXPECT_FALSE(has(dot, "lights.data")) << dot;
}

TEST(FrameGraphDotTest, OptionalReadWithAProducerIsDotted) {
    Fixture f;
    f.passes.push_back(pass("lighting.upload", "org.atoll.lighting", {}, {"lights.data"}));
    ResourceInfo lights;
    lights.name = "lights.data";
    lights.format = ATOLL_FORMAT_BUFFER;
    lights.width = 4096;
    f.resources.push_back(lights);
    f.graph = compile(f.passes, f.resources, {"scene.color"});
    const auto dot = frame_graph_dot(f.passes, f.resources, f.graph, {});
    EXPECT_TRUE(has(dot, "\"r:lights.data\" -> \"p:terrain.lit\" [style=dotted];")) << dot;
    EXPECT_TRUE(has(dot, "label=\"lights.data\\nbuffer 4096 bytes\"")) << dot;
}

TEST(FrameGraphDotTest, SizesFormatsOutputsAndTimes) {
    Fixture f;
    DotOptions o;
    o.width = 1280;
    o.height = 720;
    o.outputs = {"scene.color"};
    o.title = "island.json, 1280x720";
    o.pass_ms = {{"terrain.lit", 12.5}, {"debug.view", 3.0}};
    const auto dot = frame_graph_dot(f.passes, f.resources, f.graph, o);
    EXPECT_TRUE(has(dot, "label=\"island.json, 1280x720\";")) << dot;
    EXPECT_TRUE(has(dot, "label=\"scene.color\\nRGBA16F 1280x720\", peripheries=2];")) << dot;
    EXPECT_TRUE(has(dot, "label=\"shadow.map\\nDEPTH32F 1024x1024, 2 layers\\npersistent\"")) << dot;
    EXPECT_TRUE(has(dot, "label=\"debug.half\\nRGBA8 640x360\"")) << dot;
    EXPECT_TRUE(has(dot, "label=\"#3 terrain.lit\\n12.500 ms\"")) << dot;
    EXPECT_FALSE(has(dot, "3.000 ms")) << "a culled pass shows no time\n" << dot;
    EXPECT_FALSE(has(dot, "sky.gradient\\n")) << "a pass without a time shows none\n" << dot;
}

TEST(FrameGraphDotTest, NamesAreQuoted) {
    std::vector<PassInfo> passes{pass("say \"hi\"", "org.atoll.test", {}, {"scene.color"})};
    const auto g = compile(passes, {}, {"scene.color"});
    const auto dot = frame_graph_dot(passes, {}, g, {});
    EXPECT_TRUE(has(dot, "\"p:say \\\"hi\\\"\" [shape=box, label=\"#1 say \\\"hi\\\"\"")) << dot;
}

TEST(FrameGraphDotTest, FormatNames) {
    EXPECT_EQ(format_name(ATOLL_FORMAT_RGBA16F), "RGBA16F");
    EXPECT_EQ(format_name(ATOLL_FORMAT_DEPTH24_STENCIL8), "DEPTH24_STENCIL8");
    EXPECT_EQ(format_name(ATOLL_FORMAT_BUFFER), "buffer");
    EXPECT_EQ(format_name(static_cast<atoll_format>(99)), "format 99");
}
