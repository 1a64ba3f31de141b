// Per-sample random numbers for the renderer. Every value is a hash of (pixel, sample index,
// seed, dimension) with no state shared between samples, so an image is bit-identical for
// any thread count, tile size or tile order, and a crop renders the same pixels as the full
// frame.
#pragma once

#include <cstdint>

#include <glm/vec2.hpp>

namespace gabortrace {

// A 64-bit avalanche mixer (the splitmix64 finaliser): every input bit flips about half of
// the output bits, which is what makes neighbouring keys give unrelated streams.
inline std::uint64_t mixBits(std::uint64_t z) {
    z ^= z >> 30;
    z *= 0xbf58476d1ce4e5b9ULL;
    z ^= z >> 27;
    z *= 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return z;
}

class PixelSampler {
public:
    // Dimensions the camera and film use; path vertices start at kFirstPathDimension.
    static constexpr std::uint32_t kFilmDimension = 0;
    static constexpr std::uint32_t kFirstPathDimension = 4;
    // Dimensions reserved per path vertex, so a vertex's numbers do not shift when an earlier
    // vertex draws fewer of them (e.g. an alpha test that was skipped).
    static constexpr std::uint32_t kDimensionsPerVertex = 16;

    PixelSampler() = default;  // a placeholder, to be assigned before use
    PixelSampler(std::uint32_t px, std::uint32_t py, std::uint32_t sampleIndex, std::uint64_t seed)
        : key_(mixBits(mixBits(mixBits(seed + 0x2545f4914f6cdd1dULL) ^
                               ((static_cast<std::uint64_t>(py) << 32) | px)) ^
                       sampleIndex)) {}

    // Moves to the first dimension of path vertex `depth` (0 = the camera ray's hit).
    void startVertex(int depth) {
        dimension_ = kFirstPathDimension + static_cast<std::uint32_t>(depth) * kDimensionsPerVertex;
    }
    void setDimension(std::uint32_t d) { dimension_ = d; }
    std::uint32_t dimension() const { return dimension_; }

    // A uniform number in [0, 1) with 24 bits, so that it is exactly representable as float
    // and never rounds up to 1.
    float next1D() { return toUnit(mixBits(key_ ^ (dimension_++ * 0x9e3779b97f4a7c15ULL))); }
    glm::vec2 next2D() {
        const float a = next1D();
        return {a, next1D()};
    }
    // 64 random bits for decisions that need an integer (stochastic alpha).
    std::uint64_t nextBits() { return mixBits(key_ ^ (dimension_++ * 0x9e3779b97f4a7c15ULL)); }

    static float toUnit(std::uint64_t bits) {
        return static_cast<float>(bits >> 40) * (1.0f / 16777216.0f);
    }

private:
    std::uint64_t key_ = 0;
    std::uint32_t dimension_ = kFirstPathDimension;
};

}  // namespace gabortrace
