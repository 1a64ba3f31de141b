// The per-cell random stream of sparse convolution noise: seeding, the paper's LCG,
// uniform variates and Knuth's Poisson sampler. Header-only so the evaluators inline it.
// Same seed, same stream, on every machine and thread count.
#pragma once

#include <cmath>
#include <cstdint>

#include "gabor/params.h"

namespace gabor {

// The multiplier of Lagae et al. 2009 (Borosh & Niederreiter 1983), modulo 2^32.
inline constexpr std::uint32_t kLcgMultiplier = 3039177861u;

// Interleaves the low 16 bits of x and y (x in the even bits), as the paper's Morton seeding.
constexpr std::uint32_t mortonCode(std::uint32_t x, std::uint32_t y) {
    auto spread = [](std::uint32_t v) {
        v &= 0xffffu;
        v = (v | (v << 8)) & 0x00ff00ffu;
        v = (v | (v << 4)) & 0x0f0f0f0fu;
        v = (v | (v << 2)) & 0x33333333u;
        v = (v | (v << 1)) & 0x55555555u;
        return v;
    };
    return spread(x) | (spread(y) << 1);
}

// A 32-bit avalanche finaliser (xor-shift-multiply, the shape of MurmurHash3's fmix32): it
// decorrelates the LCG streams of neighbouring cells, whose raw seeds differ by a few units.
constexpr std::uint32_t mixBits(std::uint32_t h) {
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    return h;
}

// The LCG has 0 as a fixed point; every seed that would be 0 becomes 1, as in the paper.
constexpr std::uint32_t nonZeroSeed(std::uint32_t s) { return s == 0u ? 1u : s; }

constexpr std::uint32_t cellSeed2D(std::int32_t ix, std::int32_t iy, std::uint32_t offset,
                                   Seeding seeding) {
    const std::uint32_t morton =
        mortonCode(static_cast<std::uint32_t>(ix), static_cast<std::uint32_t>(iy));
    if (seeding == Seeding::Paper) return nonZeroSeed(morton + offset);
    // Hash both coordinates in full (not just their low 16 bits) so far-away cells never repeat.
    const std::uint32_t h = mixBits(static_cast<std::uint32_t>(ix) * 0x9e3779b1u ^
                                    mixBits(static_cast<std::uint32_t>(iy) + offset));
    return nonZeroSeed(mixBits(h + offset));
}

constexpr std::uint32_t cellSeed3D(std::int32_t ix, std::int32_t iy, std::int32_t iz,
                                   std::uint32_t offset, Seeding seeding) {
    if (seeding == Seeding::Paper) {
        // 3D Morton code of the low 10 bits of each coordinate.
        auto spread3 = [](std::uint32_t v) {
            v &= 0x3ffu;
            v = (v | (v << 16)) & 0x030000ffu;
            v = (v | (v << 8)) & 0x0300f00fu;
            v = (v | (v << 4)) & 0x030c30c3u;
            v = (v | (v << 2)) & 0x09249249u;
            return v;
        };
        const std::uint32_t m = spread3(static_cast<std::uint32_t>(ix)) |
                                (spread3(static_cast<std::uint32_t>(iy)) << 1) |
                                (spread3(static_cast<std::uint32_t>(iz)) << 2);
        return nonZeroSeed(m + offset);
    }
    std::uint32_t h = mixBits(static_cast<std::uint32_t>(iz) + offset);
    h = mixBits(static_cast<std::uint32_t>(iy) ^ h * 0x9e3779b1u);
    h = mixBits(static_cast<std::uint32_t>(ix) ^ h * 0x9e3779b1u);
    return nonZeroSeed(mixBits(h + offset));
}

class Lcg {
public:
    explicit constexpr Lcg(std::uint32_t seed) : state_(seed) {}

    constexpr std::uint32_t next() {
        state_ *= kLcgMultiplier;
        return state_;
    }
    // Uniform in [0, 1).
    float uniform() { return static_cast<float>(next()) * 0x1p-32f; }
    float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
    double uniformDouble() { return static_cast<double>(next()) * 0x1p-32; }

    // Knuth's multiplication method; `expMinusMean` = exp(-mean) is passed in because it is
    // the same for every cell of a noise. Capped so a pathological stream cannot loop long.
    // The product runs in double: exp(-mean) stays representable up to kMaxImpulsesPerKernel.
    int poisson(double expMinusMean, int cap) {
        double t = uniformDouble();
        int k = 0;
        while (t > expMinusMean && k < cap) {
            ++k;
            t *= uniformDouble();
        }
        return k;
    }

    constexpr std::uint32_t state() const { return state_; }

private:
    std::uint32_t state_;
};

}  // namespace gabor
