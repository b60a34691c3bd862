// One hash for cache keys: a pass's depends_hash, what a kept result was made from. 64-bit
// FNV-1a over bytes, chained from a seed (a generation counter, the last key). Equal inputs give
// equal keys; it is no checksum against deliberate collisions.
//
//     return atl::Hash(host().params_generation()).add(setup).add(ctx.frame()).value();
#ifndef ATOLL_HASH_HPP
#define ATOLL_HASH_HPP

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>

namespace atl {

class Hash {
public:
    static constexpr uint64_t k_offset_basis = 14695981039346656037ull;

    Hash() = default;
    explicit Hash(uint64_t seed) : value_(seed) {}

    Hash &bytes(const void *data, size_t n) {
        const auto *p = static_cast<const unsigned char *>(data);
        for (size_t k = 0; k < n; ++k) value_ = (value_ ^ p[k]) * 1099511628211ull;
        return *this;
    }
    // The bytes of a value; padding inside a struct counts, so zero-initialise what is hashed.
    template <class T>
    Hash &add(const T &v) {
        static_assert(std::is_trivially_copyable_v<T>,
                      "atl::Hash::add takes trivially copyable values; use bytes() for the rest");
        return bytes(&v, sizeof v);
    }
    // Its length, then its characters: "ab" + "c" and "a" + "bc" differ.
    Hash &add(const std::string &s) { return add(uint64_t(s.size())).bytes(s.data(), s.size()); }

    uint64_t value() const { return value_; }

private:
    uint64_t value_ = k_offset_basis;
};

} // namespace atl

#endif // ATOLL_HASH_HPP
