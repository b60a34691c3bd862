// Resource names that resolve or fail (graph/resource_names.hpp): GL-free.
#include "graph/resource_names.hpp"

#include <gtest/gtest.h>

using namespace atl::graph;

namespace {
PassInfo pass(std::vector<std::string> reads, std::vector<std::string> writes, std::vector<std::string> optional) {
    PassInfo p;
    p.name = "water.draw";
    p.owner = "org.atoll.water";
    p.reads = std::move(reads);
    p.writes = std::move(writes);
    p.optional_reads = std::move(optional);
    return p;
}
} // namespace

TEST(ResourceNamesTest, MisspeltOptionalReadIsNamedWithTheNearestKnownName) {
    const auto unknown = unknown_names({pass({"scene.color"}, {"scene.color"}, {"shadows.maps", "lights.data"})}, {});
    ASSERT_EQ(unknown.size(), 1u);
    EXPECT_EQ(unknown[0].name, "shadows.maps");
    ASSERT_FALSE(unknown[0].nearest.empty());
    EXPECT_EQ(unknown[0].nearest[0], "shadow.maps");
    EXPECT_EQ(unknown[0].message(),
              "pass 'water.draw' of plugin 'org.atoll.water' optionally reads 'shadows.maps', which no loaded plugin "
              "declares and is not a well-known resource; did you mean 'shadow.maps'?");
}

TEST(ResourceNamesTest, DeclaredAndWellKnownNamesPass) {
    // The lighting contract's names are known without the lighting plugin loaded.
    EXPECT_TRUE(unknown_names({pass({"scene.depth", "water.foam"}, {"display.color"},
                                    {"lights.data", "shadow.maps", "lights.clusters", "tessellation.policy"})},
                              {"water.foam"})
                    .empty());
}

TEST(ResourceNamesTest, ReadsAndWritesAreCheckedToo) {
    const auto unknown = unknown_names({pass({"scene.colour"}, {"water.fome"}, {})}, {"water.foam"});
    ASSERT_EQ(unknown.size(), 2u);
    EXPECT_STREQ(unknown[0].use, "reads");
    EXPECT_EQ(unknown[0].nearest, std::vector<std::string>{"scene.color"});
    EXPECT_STREQ(unknown[1].use, "writes");
    EXPECT_EQ(unknown[1].nearest, std::vector<std::string>{"water.foam"});
}

TEST(ResourceNamesTest, FarNamesSuggestNothing) {
    const auto unknown = unknown_names({pass({}, {}, {"volumetric.fog"})}, {});
    ASSERT_EQ(unknown.size(), 1u);
    EXPECT_TRUE(unknown[0].nearest.empty());
    EXPECT_NE(unknown[0].message().find("declare it with add_resource or check its spelling"), std::string::npos);
}
