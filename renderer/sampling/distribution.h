// Piecewise-constant distributions for importance sampling: 1D over [0, 1) (light
// selection, rows of an image) and 2D over [0, 1)^2 (environment maps), sampled in
// constant time by Walker's alias method, with the density of any point.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

namespace gabortrace {

class Distribution1D {
public:
    Distribution1D() = default;
    // Weights must be >= 0 and finite; when they sum to zero the distribution is uniform.
    explicit Distribution1D(std::span<const float> weights);

    std::size_t size() const { return weights_.size(); }
    float integral() const { return integral_; }  // mean weight (the integral over [0, 1))

    // Picks bin i with probability weight_i / sum; `remapped` returns a fresh uniform number
    // in [0, 1) made from the bits of u the choice did not use, so one random number serves
    // both the choice and a continuous offset (with about 24 - log2(n) bits left for it).
    std::size_t sampleDiscrete(float u, float* probability = nullptr,
                               float* remapped = nullptr) const;
    float discreteProbability(std::size_t i) const { return probability_[i]; }

    // A continuous sample in [0, 1) and its density.
    float sampleContinuous(float u, float* pdf = nullptr, std::size_t* bin = nullptr) const;
    float continuousPdf(float x) const;

private:
    std::vector<float> weights_;
    std::vector<float> probability_;
    std::vector<float> aliasThreshold_;  // per bin: keep it when the fraction is below this
    std::vector<std::uint32_t> alias_;   // else take this bin
    float integral_ = 0.0f;
};

class Distribution2D {
public:
    Distribution2D() = default;
    // Row-major weights, `width` columns by `height` rows; v indexes rows.
    Distribution2D(std::span<const float> weights, int width, int height);

    glm::vec2 sample(glm::vec2 u, float* pdf) const;  // (u, v) in [0, 1)^2 and its density
    float pdf(glm::vec2 uv) const;
    float integral() const { return marginal_.integral(); }

private:
    std::vector<Distribution1D> rows_;
    Distribution1D marginal_;
    int width_ = 0, height_ = 0;
};

}  // namespace gabortrace
