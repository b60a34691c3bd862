// atl::Hash (atoll/hash.hpp) is 64-bit FNV-1a: the published test vectors, chaining, and the
// length that keeps two strings' split apart.
#include "atoll/hash.hpp"

#include <gtest/gtest.h>

TEST(HashTest, MatchesFnv1aTestVectors) {
    EXPECT_EQ(atl::Hash().value(), 0xcbf29ce484222325ull);
    EXPECT_EQ(atl::Hash().bytes("a", 1).value(), 0xaf63dc4c8601ec8cull);
    EXPECT_EQ(atl::Hash().bytes("foobar", 6).value(), 0x85944171f73967e8ull);
}

TEST(HashTest, ChainsFromItsSeed) {
    const uint64_t first = atl::Hash().bytes("foo", 3).value();
    EXPECT_EQ(atl::Hash(first).bytes("bar", 3).value(), atl::Hash().bytes("foobar", 6).value());
    EXPECT_NE(atl::Hash(1).add(uint64_t(7)).value(), atl::Hash(2).add(uint64_t(7)).value());
}

TEST(HashTest, StringsHashTheirLengthFirst) {
    EXPECT_NE(atl::Hash().add(std::string("ab")).add(std::string("c")).value(),
              atl::Hash().add(std::string("a")).add(std::string("bc")).value());
    EXPECT_EQ(atl::Hash().add(std::string("abc")).value(), atl::Hash().add(std::string("abc")).value());
}
