// Per-sample random numbers for the renderer, keyed by (pixel, sample index, seed, dimension)
// with no state shared between samples, so an image is bit-identical for any thread count,
// tile size or tile order, and a crop renders the same pixels as the full frame.
// Two kinds (docs/sampling.md): `sobol` (the default), padded Owen-scrambled Sobol' pairs
// whose every power-of-two prefix per pixel is a (0,2)-net, and `independent` hashes.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include <glm/vec2.hpp>

#include "sampling/sobol.h"

namespace gabortrace {

enum class SamplerKind { Sobol, Independent };
std::string_view toString(SamplerKind kind);
std::optional<SamplerKind> parseSamplerKind(std::string_view name);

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
    // Dimensions the camera and film use (0-1 the pixel filter, 2-3 reserved for a lens);
    // path vertices start at kFirstPathDimension.
    static constexpr std::uint32_t kFilmDimension = 0;
    static constexpr std::uint32_t kFirstPathDimension = 4;
    // Dimensions reserved per path vertex, so a vertex's numbers do not shift when an earlier
    // vertex draws fewer of them (e.g. an alpha test that was skipped).
    static constexpr std::uint32_t kDimensionsPerVertex = 16;

    PixelSampler() = default;  // a placeholder, to be assigned before use
    PixelSampler(std::uint32_t px, std::uint32_t py, std::uint32_t sampleIndex, std::uint64_t seed,
                 SamplerKind kind = SamplerKind::Sobol)
        : pixelKey_(mixBits(mixBits(seed + 0x2545f4914f6cdd1dULL) ^
                            ((static_cast<std::uint64_t>(py) << 32) | px))),
          key_(mixBits(pixelKey_ ^ sampleIndex)),
          index_(sampleIndex),
          kind_(kind) {}

    // Moves to the first dimension of path vertex `depth` (0 = the camera ray's hit).
    void startVertex(int depth) {
        dimension_ = kFirstPathDimension + static_cast<std::uint32_t>(depth) * kDimensionsPerVertex;
    }
    void setDimension(std::uint32_t d) { dimension_ = d; }
    std::uint32_t dimension() const { return dimension_; }
    SamplerKind kind() const { return kind_; }

    // A uniform number in [0, 1) with 24 bits, so that it is exactly representable as float
    // and never rounds up to 1. Sobol: stratified over the pixel's samples in this dimension.
    float next1D() {
        const std::uint32_t d = dimension_++;
        if (kind_ == SamplerKind::Independent) return toUnit(hashOf(key_, d));
        const std::uint64_t h = hashOf(pixelKey_, d);
        const std::uint32_t i = sobol::shuffleIndex(index_, static_cast<std::uint32_t>(h));
        return sobol::toUnitFloat(
            sobol::owenScramble(sobol::firstDimension(i), static_cast<std::uint32_t>(h >> 32)));
    }
    // Two numbers of one pair of dimensions. Sobol: the pixel's samples form a (0,2)-sequence
    // in the pair (every power-of-two prefix a (0,m,2)-net), decorrelated from other pairs.
    glm::vec2 next2D() {
        const std::uint32_t d = dimension_;
        dimension_ += 2;
        if (kind_ == SamplerKind::Independent)
            return {toUnit(hashOf(key_, d)), toUnit(hashOf(key_, d + 1))};
        const std::uint64_t h = hashOf(pixelKey_, d);
        const std::uint32_t scramble =
            static_cast<std::uint32_t>(mixBits(h ^ 0x6a09e667f3bcc909ULL));
        const std::uint32_t i = sobol::shuffleIndex(index_, static_cast<std::uint32_t>(h));
        return {sobol::toUnitFloat(sobol::owenScramble(sobol::firstDimension(i),
                                                       static_cast<std::uint32_t>(h >> 32))),
                sobol::toUnitFloat(sobol::owenScramble(sobol::secondDimension(i), scramble))};
    }
    // 64 random bits for decisions that need an integer (stochastic alpha): always a hash of
    // the sample, never stratified.
    std::uint64_t nextBits() { return hashOf(key_, dimension_++); }

    static float toUnit(std::uint64_t bits) {
        return static_cast<float>(bits >> 40) * (1.0f / 16777216.0f);
    }

private:
    static std::uint64_t hashOf(std::uint64_t key, std::uint32_t dimension) {
        return mixBits(key ^ (dimension * 0x9e3779b97f4a7c15ULL));
    }

    std::uint64_t pixelKey_ = 0;  // pixel and seed: what the Sobol' scrambles are keyed by
    std::uint64_t key_ = 0;       // pixel, seed and sample index: the independent hashes
    std::uint32_t index_ = 0;
    std::uint32_t dimension_ = kFirstPathDimension;
    SamplerKind kind_ = SamplerKind::Sobol;
};

}  // namespace gabortrace
