// Target-independent pieces of the SIMD fast paths (internal to noise/): LCG jump-ahead
// tables, which let vector lanes draw many impulses of one cell's stream at once, and the
// growable aligned scratch the evaluators keep per thread.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <hwy/aligned_allocator.h>

#include "gabor/random.h"

namespace gabor::detail {

// a^n mod 2^32 for the stream's multiplier a: n steps of the LCG in one multiplication.
constexpr std::uint32_t lcgPower(std::uint64_t n) {
    std::uint32_t result = 1u;
    std::uint32_t base = kLcgMultiplier;
    while (n != 0) {
        if (n & 1u) result *= base;
        base *= base;
        n >>= 1;
    }
    return result;
}

// Widest vector the evaluators use (16 float lanes, AVX-512); narrower targets use a prefix.
inline constexpr std::size_t kMaxLanes = 16;

// Multipliers for drawing impulses in lanes. Impulse i of a cell takes `draws` consecutive
// LCG outputs; if s is the state before impulse 0, component k of impulse l is the output
// s * a^(l draws + k + 1). lane[k][l] holds that power; stride[L] = a^(L draws) advances s
// past L impulses.
struct JumpTable {
    alignas(64) std::uint32_t lane[5][kMaxLanes];
    std::uint32_t stride[kMaxLanes + 1];
};

constexpr JumpTable makeJumpTable(int draws) {
    JumpTable t{};
    for (int k = 0; k < 5; ++k) {
        for (std::size_t l = 0; l < kMaxLanes; ++l) {
            t.lane[k][l] = lcgPower(l * static_cast<std::uint64_t>(draws) + k + 1);
        }
    }
    for (std::size_t n = 0; n <= kMaxLanes; ++n) {
        t.stride[n] = lcgPower(n * static_cast<std::uint64_t>(draws));
    }
    return t;
}

// Indexed by draws per impulse - 3 (anisotropic 3, isotropic 4, band-limited 5).
inline constexpr std::array<JumpTable, 3> kJumpTables = {makeJumpTable(3), makeJumpTable(4),
                                                         makeJumpTable(5)};

// a^n for the states after a Poisson draw of n - 1 impulses (n draws). The table covers every
// count the sampler can return for kMaxImpulsesPerKernel; lcgPowerFast falls back beyond it.
inline constexpr std::size_t kPowerTableSize = 1024;
inline constexpr auto kLcgPowers = [] {
    std::array<std::uint32_t, kPowerTableSize> p{};
    std::uint32_t v = 1u;
    for (auto& e : p) {
        e = v;
        v *= kLcgMultiplier;
    }
    return p;
}();

inline std::uint32_t lcgPowerFast(std::size_t n) {
    return n < kPowerTableSize ? kLcgPowers[n] : lcgPower(n);
}

// The table for packing the lanes a mask keeps to the front of a vector (KeptLanes in
// noise_simd-inl.h), a namespace-scope constant: Highway 1.0.3's own Compress keeps its table
// in a function-local constexpr array, which GCC 12 copies onto the stack at every call.
//
// For a 4-lane mask m: the byte shuffle that moves the kept 32-bit lanes to the front.
struct KeptBytesTable {
    alignas(16) std::uint8_t index[16][16];
};

inline constexpr KeptBytesTable kKeptBytes4 = [] {
    KeptBytesTable table{};
    for (std::uint32_t mask = 0; mask < 16; ++mask) {
        std::uint32_t slot = 0;
        for (std::uint32_t lane = 0; lane < 4; ++lane) {
            if (!((mask >> lane) & 1u)) continue;
            for (std::uint32_t byte = 0; byte < 4; ++byte) {
                table.index[mask][4 * slot + byte] = static_cast<std::uint8_t>(4 * lane + byte);
            }
            ++slot;
        }
    }
    return table;
}();

// For an 8-lane mask m: the lane indices that move the kept 32-bit lanes to the front of an
// 8-lane vector in one permutation (the unkept lanes after them).
struct KeptLanesTable {
    alignas(32) std::int32_t index[256][8];
};

inline constexpr KeptLanesTable kKeptLanes8 = [] {
    KeptLanesTable table{};
    for (std::uint32_t mask = 0; mask < 256; ++mask) {
        std::int32_t slot = 0;
        for (std::int32_t lane = 0; lane < 8; ++lane) {
            if ((mask >> lane) & 1u) table.index[mask][slot++] = lane;
        }
        for (std::int32_t lane = 0; lane < 8; ++lane) {
            if (!((mask >> lane) & 1u)) table.index[mask][slot++] = lane;
        }
    }
    return table;
}();

// A 64-byte aligned array that only grows. Contents are not kept across growth.
template <typename T>
class AlignedBuffer {
public:
    T* data() { return data_.get(); }
    T* ensure(std::size_t size) {
        if (size > size_) {
            data_ = hwy::AllocateAligned<T>(size);
            size_ = size;
        }
        return data_.get();
    }

private:
    hwy::AlignedFreeUniquePtr<T[]> data_{nullptr, hwy::AlignedFreer()};
    std::size_t size_ = 0;
};

// Scratch of GaborNoise::evaluateRow, per thread: per-pixel data of the row, per-cell
// streams of a chunk of cell columns, and the impulses of one cell column.
struct RowScratch {
    AlignedBuffer<float> frac, cellRel, acc;
    AlignedBuffer<std::int32_t> cellIndex, cellX, cellY, counts;
    AlignedBuffer<std::uint32_t> seeds, states;
    AlignedBuffer<float> u, dy, weight, fx, fy;
};

// Name of the Highway target the dispatcher chose on this CPU (e.g. "AVX3").
const char* simdTargetName();

// The Highway targets (hwy::HWY_AVX2, ...) this CPU supports and the library has code for, best
// first: those hwy::SetSupportedTargetsForTest may make the dispatcher choose (tests and
// benchmarks run each). From the library's own list, whatever the caller was compiled for.
std::vector<std::int64_t> supportedSimdTargets();

}  // namespace gabor::detail
