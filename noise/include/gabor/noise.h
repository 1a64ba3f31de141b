// 2D Gabor noise by sparse convolution (Lagae et al. 2009) in texture space.
// A GaborNoise is immutable after construction and holds no mutable state, so one instance
// serves every thread. Points are in noise units; the kernel radius r sets the cell size.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "gabor/params.h"

namespace gabor {

// The impulses of one cell, structure-of-arrays. Positions are in cell units, [0, 1)^2
// inside the cell; (fx, fy) is the kernel's frequency vector F = F0 (cos w0, sin w0).
struct CellImpulses {
    std::vector<float> u, v, weight, fx, fy;
    int count = 0;
};

class GaborNoise {
public:
    // Throws std::invalid_argument with validateParams()'s message when params are invalid.
    explicit GaborNoise(const GaborParams& params);

    const GaborParams& params() const { return params_; }
    // Truncation radius r = sqrt(-ln 0.05 / pi) / a: the envelope is cut at 5% of its peak
    // (Window::Truncated) or tapered to 0 there (Window::Smooth, params.h).
    float radius() const { return radius_; }
    // Poisson density lambda of impulses per unit area.
    double impulseDensity() const { return density_; }
    double meanImpulsesPerCell() const { return meanPerCell_; }
    // Upper bound on the impulses one cell can hold (the Poisson sampler's cap).
    int maxImpulsesPerCell() const { return maxPerCell_; }

    // The impulses of cell (ix, iy), drawn from that cell's own random stream.
    void cellImpulses(glm::ivec2 cell, CellImpulses& out) const;

    // Noise at x: the fastest implementation this CPU has (SIMD, dynamic dispatch).
    float evaluate(glm::vec2 x) const;
    // The same algorithm written plainly, one impulse at a time: the reference that tests
    // and benchmarks compare the fast paths against.
    float evaluateScalar(glm::vec2 x) const;

    // out[i] = noise at start + i * step. Same values as evaluate() to float rounding, but
    // shares each cell's impulses between neighbouring points; deterministic for given
    // arguments, so splitting an image into rows in any order gives identical results.
    void evaluateRow(glm::vec2 start, glm::vec2 step, std::span<float> out) const;

private:
    GaborParams params_;
    float radius_;
    double density_;
    double meanPerCell_;
    double expMinusMean_;
    int maxPerCell_;
};

// Truncation radius of a kernel of width a (5% envelope cut).
double kernelRadius(double a);

}  // namespace gabor
