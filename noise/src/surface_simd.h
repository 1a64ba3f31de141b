// Target-independent pieces of the SIMD paths of surface, sliced and solid noise (internal to
// noise/): the LCG jump-ahead tables for the 3D lattice's 4 to 7 draws per impulse, the
// per-point job the dispatcher hands to the best Highway target, and the per-thread scratch.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>

#include "gabor/filter.h"
#include "gabor/solid_noise.h"
#include "noise_simd.h"
#include "solid_internal.h"

namespace gabor::detail {

// Multipliers for drawing a cell's impulses in lanes: with s the stream's state before impulse
// 0 and D draws per impulse, component k of impulse l is the output s a^(l D + k + 1);
// stride[L] = a^(L D) advances s past L impulses.
struct JumpTable3D {
    alignas(64) std::uint32_t lane[7][kMaxLanes];
    std::uint32_t stride[kMaxLanes + 1];
};

constexpr JumpTable3D makeJumpTable3D(int draws) {
    JumpTable3D t{};
    for (int k = 0; k < 7; ++k) {
        for (std::size_t l = 0; l < kMaxLanes; ++l) {
            t.lane[k][l] = lcgPower(l * static_cast<std::uint64_t>(draws) + k + 1);
        }
    }
    for (std::size_t n = 0; n <= kMaxLanes; ++n) {
        t.stride[n] = lcgPower(n * static_cast<std::uint64_t>(draws));
    }
    return t;
}

// Indexed by draws per impulse - 4.
inline constexpr std::array<JumpTable3D, 4> kJumpTables3D = {
    makeJumpTable3D(4), makeJumpTable3D(5), makeJumpTable3D(6), makeJumpTable3D(7)};

enum class Job3DKind { SurfaceUnfiltered, SurfaceFiltered, SolidUnfiltered, SlicedFiltered };

// One evaluation: the point, its frame, and the constants of its kernels.
struct Job3D {
    Job3DKind kind = Job3DKind::SolidUnfiltered;
    glm::vec3 p{0.0f};
    glm::vec3 t{0.0f}, b{0.0f}, n{0.0f};
    float K = 0.0f;
    float piA2 = 0.0f;
    float magnitude = 0.0f;                     // |F| when the lattice does not draw it
    float fx0 = 0.0f, fy0 = 0.0f;               // surface, Fixed orientation: F in the frame
    glm::vec3 direction{0.0f};                  // solid, Fixed orientation: unit F direction
    const PlaneFootprint* footprint = nullptr;  // filtered kinds
};

// Scratch of one thread's evaluations: a batch of cells and the impulses gathered from them.
struct Scratch3D {
    AlignedBuffer<std::int32_t> cx, cy, cz, counts;
    AlignedBuffer<std::uint32_t> seeds, states;
    AlignedBuffer<float> ox, oy, oz;
    AlignedBuffer<float> a0, a1, a2, a3;
    AlignedBuffer<std::uint32_t> impulseStates;
};

// The job of a surface evaluation at x in frame f, its kind still to set: the value's and the
// gradient's paths take the same constants of the lattice.
Job3D surfaceJob(const GaborParams& p, const Lattice3D& l, const PlaneFrame& f, glm::vec3 x);

// The job's value; `stats` (if not null) receives cells, impulses and kernels of filtered jobs.
float evaluate3D(const Lattice3D& lattice, const Job3D& job, FilterStats* stats);

}  // namespace gabor::detail
