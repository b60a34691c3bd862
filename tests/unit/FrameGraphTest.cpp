#include "graph/frame_graph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>

using namespace atl::graph;

namespace {

PassInfo pass(std::string name, std::vector<std::string> reads, std::vector<std::string> writes,
              bool side_effect = false, int32_t order = 0) {
    return PassInfo{std::move(name), "org.atoll.test", std::move(reads), std::move(writes), side_effect, order, {}};
}

ResourceInfo resource(std::string name, bool persistent = false, atoll_format format = ATOLL_FORMAT_RGBA16F) {
    ResourceInfo r;
    r.name = std::move(name);
    r.format = format;
    r.persistent = persistent;
    return r;
}

std::vector<std::string> order_names(const CompiledGraph &g, const std::vector<PassInfo> &passes) {
    std::vector<std::string> names;
    for (const auto &cp : g.order) names.push_back(passes.at(cp.pass).name);
    return names;
}

const CompiledPass &compiled(const CompiledGraph &g, const std::vector<PassInfo> &passes, const std::string &name) {
    for (const auto &cp : g.order)
        if (passes.at(cp.pass).name == name) return cp;
    throw std::runtime_error("pass " + name + " is not live");
}

// Message of the GraphError that compile throws; fails the test when it throws none.
std::string error_of(const std::vector<PassInfo> &passes, const std::vector<ResourceInfo> &resources,
                     const std::vector<std::string> &outputs) {
    try {
        compile(passes, resources, outputs);
    } catch (const GraphError &e) {
        return e.what();
    }
    ADD_FAILURE() << "compile did not throw GraphError";
    return {};
}

using Strings = std::vector<std::string>;

class CountingAllocator : public TextureAllocator {
public:
    uint32_t create(const TextureKey &key) override {
        ++created;
        keys[next] = key;
        alive.insert(next);
        return next++;
    }
    void destroy(uint32_t texture) override {
        ++destroyed;
        EXPECT_EQ(alive.erase(texture), 1u) << "destroyed texture " << texture << " twice";
    }
    int created = 0, destroyed = 0;
    uint32_t next = 1;
    std::map<uint32_t, TextureKey> keys;
    std::set<uint32_t> alive;
};

} // namespace

TEST(FrameGraphTest, LinearChainRunsInDependencyOrder) {
    std::vector<PassInfo> passes{pass("a", {}, {"x"}), pass("b", {"x"}, {"y"}), pass("c", {"y"}, {"scene.color"})};
    auto g = compile(passes, {resource("x"), resource("y")}, {"scene.color"});
    EXPECT_EQ(order_names(g, passes), (Strings{"a", "b", "c"}));
    EXPECT_TRUE(g.culled.empty());
}

TEST(FrameGraphTest, OrderDoesNotDependOnRegistrationOrder) {
    std::vector<PassInfo> passes{pass("c", {"y"}, {"scene.color"}), pass("b", {"x"}, {"y"}), pass("a", {}, {"x"})};
    auto g = compile(passes, {resource("x"), resource("y")}, {"scene.color"});
    EXPECT_EQ(order_names(g, passes), (Strings{"a", "b", "c"}));
    ASSERT_EQ(g.order.size(), 3u);
    EXPECT_EQ(g.order[0].pass, 2u);
    EXPECT_EQ(g.order[2].pass, 0u);
}

TEST(FrameGraphTest, IndependentPassesKeepRegistrationOrder) {
    std::vector<PassInfo> passes{pass("z", {}, {"b"}, true), pass("y", {}, {"a"}, true), pass("x", {}, {"c"}, true)};
    auto g = compile(passes, {resource("a"), resource("b"), resource("c")}, {});
    EXPECT_EQ(order_names(g, passes), (Strings{"z", "y", "x"}));
}

TEST(FrameGraphTest, ModifiersRunAfterCreatorByOrderThenRegistration) {
    std::vector<PassInfo> passes{pass("tonemap", {"scene.color"}, {"ldr"}),
                                 pass("m1", {"scene.color"}, {"scene.color"}, false, 5),
                                 pass("m2", {"scene.color"}, {"scene.color"}, false, -1),
                                 pass("m3", {"scene.color"}, {"scene.color"}, false, 5),
                                 pass("m4", {"scene.color"}, {"scene.color"}, false, 0),
                                 pass("base", {}, {"scene.color"})};
    auto g = compile(passes, {resource("ldr")}, {"ldr"});
    EXPECT_EQ(order_names(g, passes), (Strings{"base", "m2", "m4", "m1", "m3", "tonemap"}));
    EXPECT_TRUE(g.culled.empty());
}

TEST(FrameGraphTest, BlendedPassFollowsEveryDepthWriterWhateverItsOrder) {
    // "water" reads scene.depth without writing it, so it sees the depth of all opaque geometry,
    // although its order (0) would put it before "primitives" (10) among scene.color's modifiers.
    std::vector<PassInfo> passes{
        pass("sky", {}, {"scene.color", "scene.depth"}),
        pass("terrain", {"scene.color", "scene.depth"}, {"scene.color", "scene.depth"}),
        pass("water", {"scene.color", "scene.depth"}, {"scene.color"}),
        pass("primitives", {"scene.color", "scene.depth"}, {"scene.color", "scene.depth"}, false, 10),
        pass("fog", {"scene.color"}, {"scene.color"}, false, 20)};
    auto g = compile(passes, {}, {"scene.color"});
    EXPECT_EQ(order_names(g, passes), (Strings{"sky", "terrain", "primitives", "water", "fog"}));
    EXPECT_TRUE(g.culled.empty());
}

TEST(FrameGraphTest, BlendedPassesAmongThemselvesKeepTheirOrder) {
    std::vector<PassInfo> passes{
        pass("sky", {}, {"scene.color", "scene.depth"}),
        pass("glass", {"scene.color", "scene.depth"}, {"scene.color"}, false, 5),
        pass("water", {"scene.color", "scene.depth"}, {"scene.color"}, false, -5),
        pass("terrain", {"scene.color", "scene.depth"}, {"scene.color", "scene.depth"}, false, 50)};
    auto g = compile(passes, {}, {"scene.color"});
    EXPECT_EQ(order_names(g, passes), (Strings{"sky", "terrain", "water", "glass"}));
}

TEST(FrameGraphTest, DataThatContradictsItselfIsStillACycle) {
    // "ssr" modifies scene.depth and reads the finished scene.color; "water" modifies
    // scene.color and reads the finished scene.depth: each must follow the other.
    std::vector<PassInfo> passes{pass("sky", {}, {"scene.color", "scene.depth"}),
                                 pass("water", {"scene.color", "scene.depth"}, {"scene.color"}),
                                 pass("ssr", {"scene.color", "scene.depth"}, {"scene.depth"})};
    auto msg = error_of(passes, {}, {"scene.color"});
    EXPECT_NE(msg.find("cycle: water -> ssr -> water"), std::string::npos) << msg;
}

TEST(FrameGraphTest, OutputKeepsWholeModifierChainAlive) {
    std::vector<PassInfo> passes{pass("base", {}, {"scene.color"}), pass("fog", {"scene.color"}, {"scene.color"}),
                                 pass("dead", {"scene.color"}, {"x"})};
    auto g = compile(passes, {resource("x")}, {"scene.color"});
    EXPECT_EQ(order_names(g, passes), (Strings{"base", "fog"}));
    EXPECT_EQ(g.culled, (std::vector<size_t>{2}));
}

TEST(FrameGraphTest, CullsPassWhoseOutputNobodyReads) {
    std::vector<PassInfo> passes{pass("lit", {}, {"scene.color"}), pass("unused", {}, {"x"})};
    auto g = compile(passes, {resource("x")}, {"scene.color"});
    EXPECT_EQ(order_names(g, passes), (Strings{"lit"}));
    EXPECT_EQ(g.culled, (std::vector<size_t>{1}));
}

TEST(FrameGraphTest, CullsChainFeedingOnlyCulledPasses) {
    std::vector<PassInfo> passes{pass("a", {}, {"x"}), pass("b", {"x"}, {"y"}), pass("lit", {}, {"scene.color"}),
                                 pass("c", {"y"}, {"z"})};
    auto g = compile(passes, {resource("x"), resource("y"), resource("z")}, {"scene.color"});
    EXPECT_EQ(order_names(g, passes), (Strings{"lit"}));
    EXPECT_EQ(g.culled, (std::vector<size_t>{0, 1, 3}));
    EXPECT_EQ(g.live_resources, (Strings{"scene.color"}));
}

TEST(FrameGraphTest, SideEffectPassSurvivesAndKeepsItsProducers) {
    std::vector<PassInfo> passes{pass("shadow", {}, {"shadow.map"}), pass("debug", {"shadow.map"}, {}, true),
                                 pass("other", {}, {"x"})};
    auto g = compile(passes, {resource("shadow.map"), resource("x")}, {});
    EXPECT_EQ(order_names(g, passes), (Strings{"shadow", "debug"}));
    EXPECT_EQ(g.culled, (std::vector<size_t>{2}));
}

TEST(FrameGraphTest, CulledPassCallbacksAreNeverInvoked) {
    std::vector<PassInfo> passes{pass("gbuffer", {}, {"gbuf"}), pass("ssao", {"gbuf"}, {"ao"}),
                                 pass("blur", {"ao"}, {"ao.blur"}), pass("lit", {"gbuf"}, {"scene.color"}),
                                 pass("hud", {"scene.color"}, {}, true)};
    std::vector<int> calls(passes.size(), 0);
    std::vector<std::function<void()>> callbacks;
    for (size_t i = 0; i < passes.size(); ++i) callbacks.push_back([&calls, i] { ++calls[i]; });

    auto g = compile(passes, {resource("gbuf"), resource("ao"), resource("ao.blur")}, {"scene.color"});
    for (const auto &cp : g.order) callbacks.at(cp.pass)();

    EXPECT_EQ(g.culled, (std::vector<size_t>{1, 2}));
    EXPECT_EQ(calls, (std::vector<int>{1, 0, 0, 1, 1}));
}

TEST(FrameGraphTest, CycleErrorNamesPassesInOrder) {
    std::vector<PassInfo> passes{pass("a", {"z"}, {"x"}), pass("b", {"x"}, {"y"}), pass("c", {"y"}, {"z"}),
                                 pass("after", {"x"}, {"w"})};
    auto msg = error_of(passes, {resource("x"), resource("y"), resource("z"), resource("w")}, {"w"});
    EXPECT_NE(msg.find("cycle: a -> b -> c -> a"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("after"), std::string::npos) << msg;
}

TEST(FrameGraphTest, TwoPassCycleStartsAtLowestRegistration) {
    std::vector<PassInfo> passes{pass("first", {"q"}, {"p"}), pass("second", {"p"}, {"q"})};
    auto msg = error_of(passes, {resource("p"), resource("q")}, {});
    EXPECT_NE(msg.find("cycle: first -> second -> first"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'first' writes 'p' read by 'second'"), std::string::npos) << msg;
}

TEST(FrameGraphTest, MissingProducerIsAnError) {
    std::vector<PassInfo> passes{pass("lit", {"shadow.map"}, {"scene.color"})};
    auto msg = error_of(passes, {resource("shadow.map")}, {"scene.color"});
    EXPECT_NE(msg.find("missing producer"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'shadow.map'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'lit'"), std::string::npos) << msg;
}

TEST(FrameGraphTest, CulledPassesNeedNoProducers) {
    // A debug view outputs the terrain's normals; the lit pass nobody reads would need
    // scene.color and a shadow map nobody writes, and a fog pass modifies what nobody creates.
    std::vector<PassInfo> passes{pass("lit", {"shadow.map", "scene.color"}, {"scene.color"}),
                                 pass("fog", {"fog.tex"}, {"fog.tex"}), pass("normals", {}, {"terrain.normals"})};
    auto g = compile(passes, {resource("shadow.map"), resource("fog.tex"), resource("terrain.normals")},
                     {"terrain.normals"});
    EXPECT_EQ(order_names(g, passes), (Strings{"normals"}));
    EXPECT_EQ(g.culled, (std::vector<size_t>{0, 1}));
    // The same passes with the lit pass live: its unmet read is an error again.
    auto msg = error_of(passes, {resource("shadow.map"), resource("fog.tex"), resource("terrain.normals")},
                        {"terrain.normals", "scene.color"});
    EXPECT_NE(msg.find("no pass creates it"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'lit'"), std::string::npos) << msg;
}

TEST(FrameGraphTest, PersistentResourceStillNeedsAWriter) {
    std::vector<PassInfo> passes{pass("lit", {"history"}, {"scene.color"})};
    auto msg = error_of(passes, {resource("history", true)}, {"scene.color"});
    EXPECT_NE(msg.find("missing producer"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'history'"), std::string::npos) << msg;
}

TEST(FrameGraphTest, PersistentResourceMayBeReadBeforeItIsWritten) {
    // TAA: resolve reads last frame's history, copy writes this frame's for the next one.
    std::vector<PassInfo> passes{pass("copy", {"taa.out"}, {"taa.history"}),
                                 pass("resolve", {"scene.color", "taa.history"}, {"taa.out"}),
                                 pass("lit", {}, {"scene.color"})};
    auto g = compile(passes, {resource("taa.out"), resource("taa.history", true)}, {"taa.out"});
    EXPECT_EQ(order_names(g, passes), (Strings{"lit", "resolve", "copy"}));
    EXPECT_TRUE(g.culled.empty());
    for (const auto &cp : g.order) {
        EXPECT_FALSE(std::count(cp.first_use.begin(), cp.first_use.end(), "taa.history"));
        EXPECT_FALSE(std::count(cp.last_use.begin(), cp.last_use.end(), "taa.history"));
    }
}

TEST(FrameGraphTest, PersistentResourceReadAfterWriterWhenPossible) {
    std::vector<PassInfo> passes{pass("sky", {"sky.lut"}, {"scene.color"}), pass("bake", {}, {"sky.lut"})};
    auto g = compile(passes, {resource("sky.lut", true)}, {"scene.color"});
    EXPECT_EQ(order_names(g, passes), (Strings{"bake", "sky"}));
}

TEST(FrameGraphTest, TwoCreatorsAreAnErrorNamingBoth) {
    std::vector<PassInfo> passes{pass("sky", {}, {"scene.color"}), pass("clear", {}, {"scene.color"})};
    auto msg = error_of(passes, {}, {"scene.color"});
    EXPECT_NE(msg.find("'sky'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'clear'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'scene.color'"), std::string::npos) << msg;
}

TEST(FrameGraphTest, ModifierWithoutCreatorIsAnError) {
    std::vector<PassInfo> passes{pass("fog", {"scene.color"}, {"scene.color"})};
    auto msg = error_of(passes, {}, {"scene.color"});
    EXPECT_NE(msg.find("'fog'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no pass creates it"), std::string::npos) << msg;
}

TEST(FrameGraphTest, UnknownResourceIsAnError) {
    std::vector<PassInfo> passes{pass("bloom", {"scene.color"}, {"bloom.tex"}), pass("lit", {}, {"scene.color"})};
    auto msg = error_of(passes, {resource("bloom.half")}, {"scene.color"});
    EXPECT_NE(msg.find("unknown resource 'bloom.tex' used by pass 'bloom'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("add_resource"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bloom.half"), std::string::npos) << msg;
}

TEST(FrameGraphTest, UnknownReadIsAnError) {
    std::vector<PassInfo> passes{pass("lit", {"nope"}, {"scene.color"})};
    auto msg = error_of(passes, {}, {"scene.color"});
    EXPECT_NE(msg.find("unknown resource 'nope' used by pass 'lit'"), std::string::npos) << msg;
}

TEST(FrameGraphTest, OutputNotWrittenIsAnError) {
    std::vector<PassInfo> passes{pass("lit", {}, {"scene.color"})};
    auto msg = error_of(passes, {resource("ldr")}, {"ldr"});
    EXPECT_NE(msg.find("output 'ldr'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not written"), std::string::npos) << msg;
}

TEST(FrameGraphTest, DuplicatePassNamesAreAnError) {
    std::vector<PassInfo> passes{pass("lit", {}, {"scene.color"}), pass("lit", {}, {"x"})};
    auto msg = error_of(passes, {resource("x")}, {"scene.color"});
    EXPECT_NE(msg.find("'lit'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("twice"), std::string::npos) << msg;
}

TEST(FrameGraphTest, LifetimesSpanFirstToLastLiveUse) {
    std::vector<PassInfo> passes{pass("a", {}, {"x"}), pass("b", {"x"}, {"y"}), pass("c", {"x", "y"}, {"scene.color"}),
                                 pass("dead", {"y"}, {"z"})};
    auto g = compile(passes, {resource("x"), resource("y"), resource("z")}, {"scene.color"});
    ASSERT_EQ(order_names(g, passes), (Strings{"a", "b", "c"}));
    EXPECT_EQ(compiled(g, passes, "a").first_use, (Strings{"x"}));
    EXPECT_EQ(compiled(g, passes, "a").last_use, (Strings{}));
    EXPECT_EQ(compiled(g, passes, "b").first_use, (Strings{"y"}));
    EXPECT_EQ(compiled(g, passes, "b").last_use, (Strings{}));
    EXPECT_EQ(compiled(g, passes, "c").first_use, (Strings{"scene.color"}));
    EXPECT_EQ(compiled(g, passes, "c").last_use, (Strings{"x", "y"}));
    EXPECT_EQ(g.live_resources, (Strings{"x", "y", "scene.color"}));
}

TEST(FrameGraphTest, OutputsAreNeverReleased) {
    std::vector<PassInfo> passes{pass("lit", {}, {"scene.color"}), pass("tonemap", {"scene.color"}, {"ldr"}),
                                 pass("fxaa", {"ldr"}, {"ldr"})};
    auto g = compile(passes, {resource("ldr")}, {"ldr", "scene.color"});
    ASSERT_EQ(g.order.size(), 3u);
    for (const auto &cp : g.order) EXPECT_TRUE(cp.last_use.empty()) << passes[cp.pass].name;
    EXPECT_EQ(compiled(g, passes, "tonemap").first_use, (Strings{"ldr"}));
}

TEST(FrameGraphTest, PoolSharesTextureBetweenDisjointLifetimes) {
    std::vector<ResourceInfo> resources{resource("x"), resource("z", false, ATOLL_FORMAT_RGBA8), resource("y")};
    std::vector<PassInfo> passes{pass("a", {}, {"x"}), pass("b", {"x"}, {"z"}), pass("c", {"z"}, {"y"}),
                                 pass("d", {"y"}, {"scene.color"})};
    auto g = compile(passes, resources, {"scene.color"});
    ASSERT_EQ(order_names(g, passes), (Strings{"a", "b", "c", "d"}));

    auto key_of = [&](const std::string &name) {
        for (const auto &r : resources)
            if (r.name == name) return TextureKey{r.format, 64, 64};
        return TextureKey{ATOLL_FORMAT_RGBA16F, 64, 64}; // scene.color
    };
    CountingAllocator allocator;
    std::map<std::string, uint32_t> bound;
    {
        TexturePool pool(allocator);
        for (const auto &cp : g.order) {
            for (const auto &r : cp.first_use) bound[r] = pool.acquire(key_of(r));
            for (const auto &r : cp.last_use) pool.release(bound.at(r));
        }
        EXPECT_EQ(bound.at("x"), bound.at("y"));
        EXPECT_NE(bound.at("x"), bound.at("z"));
        // scene.color has x's key but y still holds the shared texture when it is acquired.
        EXPECT_NE(bound.at("scene.color"), bound.at("y"));
        EXPECT_EQ(allocator.created, 3);
        EXPECT_EQ(pool.allocated(), 3u);
        EXPECT_EQ(allocator.destroyed, 0);
    }
    EXPECT_EQ(allocator.destroyed, 3);
    EXPECT_TRUE(allocator.alive.empty());
}

TEST(FrameGraphTest, PoolDoesNotShareDifferentKeys) {
    CountingAllocator allocator;
    TexturePool pool(allocator);
    uint32_t a = pool.acquire({ATOLL_FORMAT_RGBA16F, 64, 64});
    pool.release(a);
    uint32_t b = pool.acquire({ATOLL_FORMAT_RGBA8, 64, 64});
    uint32_t c = pool.acquire({ATOLL_FORMAT_RGBA16F, 64, 32});
    EXPECT_NE(a, b);
    EXPECT_NE(a, c);
    EXPECT_EQ(allocator.created, 3);
    EXPECT_EQ(pool.acquire({ATOLL_FORMAT_RGBA16F, 64, 64}), a);
    EXPECT_EQ(allocator.created, 3);
    // The same key while the first is still in use needs a second texture.
    EXPECT_NE(pool.acquire({ATOLL_FORMAT_RGBA16F, 64, 64}), a);
    EXPECT_EQ(allocator.created, 4);
}

TEST(FrameGraphTest, PoolRejectsReleaseOfUnknownTexture) {
    CountingAllocator allocator;
    TexturePool pool(allocator);
    EXPECT_THROW(pool.release(42), std::logic_error);
    uint32_t t = pool.acquire({ATOLL_FORMAT_R32F, 8, 8});
    pool.release(t);
    EXPECT_THROW(pool.release(t), std::logic_error);
}

TEST(FrameGraphTest, PoolCountsBytesAndClearDestroysFreeOnly) {
    CountingAllocator allocator;
    {
        TexturePool pool(allocator);
        uint32_t a = pool.acquire({ATOLL_FORMAT_RGBA16F, 64, 32}); // 64*32*8
        pool.acquire({ATOLL_FORMAT_RGBA32F, 10, 10});              // 10*10*16
        EXPECT_EQ(pool.allocated_bytes(), 16384u + 1600u);
        pool.release(a);
        EXPECT_EQ(pool.allocated_bytes(), 16384u + 1600u); // free textures are still owned
        pool.clear();
        EXPECT_EQ(allocator.destroyed, 1);
        EXPECT_EQ(allocator.alive.count(a), 0u);
        EXPECT_EQ(pool.allocated(), 1u);
        EXPECT_EQ(pool.allocated_bytes(), 1600u);
    }
    EXPECT_EQ(allocator.destroyed, 2);
    EXPECT_TRUE(allocator.alive.empty());
}

TEST(FrameGraphTest, BytesPerTexel) {
    EXPECT_EQ(bytes_per_texel(ATOLL_FORMAT_RGBA16F), 8u);
    EXPECT_EQ(bytes_per_texel(ATOLL_FORMAT_RGBA8), 4u);
    EXPECT_EQ(bytes_per_texel(ATOLL_FORMAT_RGBA32F), 16u);
    EXPECT_EQ(bytes_per_texel(ATOLL_FORMAT_R32F), 4u);
    EXPECT_EQ(bytes_per_texel(ATOLL_FORMAT_DEPTH32F), 4u);
    EXPECT_EQ(bytes_per_texel(ATOLL_FORMAT_DEPTH24_STENCIL8), 4u);
}

TEST(FrameGraphTest, OptionalReadOrdersAfterItsProducerWhenOneExists) {
    auto lit = pass("lit", {"scene.color"}, {"scene.color"});
    lit.optional_reads = {"lights.data"};
    std::vector<PassInfo> passes{pass("sky", {}, {"scene.color"}), lit, pass("lights", {}, {"lights.data"})};
    auto g = compile(passes, {resource("lights.data")}, {"scene.color"});
    EXPECT_EQ(order_names(g, passes), (Strings{"sky", "lights", "lit"}));
    EXPECT_TRUE(g.culled.empty()); // the lights pass is live because the lit pass reads it
}

TEST(FrameGraphTest, OptionalReadWithoutProducerIsIgnored) {
    auto lit = pass("lit", {}, {"scene.color"});
    lit.optional_reads = {"lights.data", "undeclared.anything"};
    std::vector<PassInfo> passes{lit};
    auto g = compile(passes, {}, {"scene.color"});
    EXPECT_EQ(order_names(g, passes), (Strings{"lit"}));
}
