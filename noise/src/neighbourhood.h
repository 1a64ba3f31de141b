// Impulse generation shared by the SIMD evaluators (internal to noise/): the impulses of the
// cells around a point, as offsets from it, drawn from the same per-cell streams and in the
// same order as GaborNoise::cellImpulses. Evaluators with their own kernel (the filtered one)
// gather here and sum themselves.
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/vec2.hpp>
#include <hwy/aligned_allocator.h>

#include "gabor/noise.h"

namespace gabor::detail {

// Everything the fast paths need from a GaborNoise, in the float/double forms the scalar
// reference uses, so that shared quantities (offsets, cuts, weights) come out bit-identical.
struct NoiseConstants {
    NoiseType type = NoiseType::Isotropic;
    int drawsPerImpulse = 3;  // LCG outputs per impulse: u, v, weight [, F0] [, w0]
    float r = 0, r2 = 0;      // truncation radius = cell side, and its square
    float piA2 = 0;           // pi a^2, the envelope's exponent per squared noise unit
    bool smooth = false;      // Window::Smooth: the envelope times (1 - d^2 / r^2)^2 (window.h)
    float invR2 = 0;          // 1 / r^2, float as evaluateScalar computes it
    float K = 0;
    double expMinusMean = 0;  // exp(-mean impulses per cell), Knuth's threshold
    int cap = 0;              // the Poisson sampler's cap (maxImpulsesPerCell)
    float F0 = 0;             // frequency of anisotropic and isotropic kernels
    float fx0 = 0, fy0 = 0;   // anisotropic frequency vector F0 (cos w0, sin w0)
    float freqLo = 0, freqSpan = 0;    // band-limited F0 = lo + span * u
    float angleLo = 0, angleSpan = 0;  // isotropic / band-limited w0 = lo + span * u
    std::uint32_t seed = 1;
    Seeding seeding = Seeding::Mixed;
};

// The calling thread's constants for `noise`, recomputed only when its parameters change
// (they are a pure function of the parameters, so a stale entry is impossible).
const NoiseConstants& noiseConstants(const GaborNoise& noise);

// Structure-of-arrays impulses, offsets (dx, dy) from the query point in noise units. The
// arrays are padded with zero-weight impulses from `count` up to `paddedCount`, a multiple of
// kImpulseBlock, so that a summation may run over whole vectors of up to 16 lanes.
class NeighbourhoodImpulses {
public:
    static constexpr std::size_t kImpulseBlock = 16;

    float* dx() { return arrays_.get(); }
    float* dy() { return arrays_.get() + capacity_; }
    float* weight() { return arrays_.get() + 2 * capacity_; }
    float* fx() { return arrays_.get() + 3 * capacity_; }
    float* fy() { return arrays_.get() + 4 * capacity_; }
    std::size_t count = 0;
    std::size_t paddedCount = 0;

    // Makes room for `impulses` impulses plus padding; keeps nothing of the old contents.
    void reserve(std::size_t impulses);
    std::size_t capacity() const { return capacity_; }

private:
    hwy::AlignedFreeUniquePtr<float[]> arrays_{nullptr, hwy::AlignedFreer()};
    std::size_t capacity_ = 0;
};

// Fills `out` with the impulses of the (2 extent + 1)^2 cells around x whose squared
// distance dx^2 + dy^2 is below cullRadius2 (pass infinity to keep them all). dx and dy are
// computed exactly as evaluateScalar computes them, (frac - cell offset - u) * r, so a cut at
// r^2 keeps exactly the impulses the scalar sum keeps. fx, fy are each impulse's frequency.
// Impulses come cell by cell (rows of cells from the lowest), in stream order within a cell.
// extent is clamped to [0, 4] (at most 9 x 9 cells). Thread-safe for distinct `out` buffers.
void gatherNeighbourhood(const GaborNoise& noise, glm::vec2 x, float cullRadius2,
                         NeighbourhoodImpulses& out, int extent = 1);

// A per-thread NeighbourhoodImpulses for callers that have no buffer of their own. Each call
// returns the same object on a thread, so do not hold two gathers in it at once.
NeighbourhoodImpulses& threadNeighbourhood();

}  // namespace gabor::detail
