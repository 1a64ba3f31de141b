// Owen-scrambled Sobol' points, padded in pairs: the first two dimensions of Sobol's sequence
// (a (0,2)-sequence in base 2) with the sample index shuffled and each coordinate scrambled by
// hash-based nested uniform scrambling (Owen 1995; the hash of Burley 2020, "Practical
// Hash-based Owen Scrambling", JCGT 9(4)). What the renderer's Sobol sampler is made of.
#pragma once

#include <array>
#include <cstdint>

namespace gabortrace::sobol {

inline std::uint32_t reverseBits(std::uint32_t x) {
    x = __builtin_bswap32(x);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x >> 4) & 0x0f0f0f0fu);
    x = ((x & 0x33333333u) << 2) | ((x >> 2) & 0x33333333u);
    x = ((x & 0x55555555u) << 1) | ((x >> 1) & 0x55555555u);
    return x;
}

// A bijection of 32-bit words in which bit k is flipped by a function of bits 0..k-1 and the
// seed only: on bit-reversed values, one draw of a nested uniform (Owen) scramble.
inline std::uint32_t laineKarrasPermutation(std::uint32_t x, std::uint32_t seed) {
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return x;
}

// Nested uniform scramble of a binary fraction held MSB first: digit d flips as a function of
// the digits before it. Preserves the (t,m,s)-net properties of the points it scrambles.
inline std::uint32_t owenScramble(std::uint32_t v, std::uint32_t seed) {
    return reverseBits(laineKarrasPermutation(reverseBits(v), seed));
}

namespace detail {
// Sobol's second dimension (primitive polynomial x + 1): direction numbers v_0 = 1/2,
// v_k = v_{k-1} xor v_{k-1}/2, i.e. the rows of Pascal's triangle mod 2. Tabulated by byte
// of the index so that a point costs four lookups.
constexpr std::array<std::array<std::uint32_t, 256>, 4> makeSecondDimensionTables() {
    std::array<std::uint32_t, 32> v{};
    v[0] = 0x80000000u;
    for (int k = 1; k < 32; ++k)
        v[k] = v[k - 1] ^ (v[k - 1] >> 1);
    std::array<std::array<std::uint32_t, 256>, 4> t{};
    for (int byte = 0; byte < 4; ++byte) {
        for (std::uint32_t b = 0; b < 256; ++b) {
            std::uint32_t y = 0;
            for (int bit = 0; bit < 8; ++bit) {
                if (b & (1u << bit)) y ^= v[byte * 8 + bit];
            }
            t[byte][b] = y;
        }
    }
    return t;
}
inline constexpr auto kSecondDimension = makeSecondDimensionTables();
}  // namespace detail

// Sobol' point `index` in dimension 0 (van der Corput) and 1, as 32-bit fractions.
inline std::uint32_t firstDimension(std::uint32_t index) {
    return reverseBits(index);
}
inline std::uint32_t secondDimension(std::uint32_t index) {
    const auto& t = detail::kSecondDimension;
    return t[0][index & 0xffu] ^ t[1][(index >> 8) & 0xffu] ^ t[2][(index >> 16) & 0xffu] ^
           t[3][index >> 24];
}

// The sample index shuffled by a nested uniform scramble of its bits read MSB first: the first
// 2^k indices map onto one aligned block of 2^k, so every power-of-two prefix of the shuffled
// sequence is still a (0,k,2)-net, while the pairs of different dimensions decorrelate.
inline std::uint32_t shuffleIndex(std::uint32_t index, std::uint32_t seed) {
    return owenScramble(index, seed);
}

// 32-bit fraction to a float in [0, 1) with 24 bits (exact, never 1).
inline float toUnitFloat(std::uint32_t v) {
    return static_cast<float>(v >> 8) * (1.0f / 16777216.0f);
}

}  // namespace gabortrace::sobol
