// Fast paths of surface, sliced and solid noise through Highway's dynamic dispatch (the best
// target of this CPU), with per-thread scratch (the noise objects themselves stay immutable).

// As in noise_fast.cpp: contracting a*b + c into an FMA would round |d|^2 and the envelope
// exponent differently from the scalar reference and so, rarely, flip an impulse across a cut.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=off")
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "surface_fast.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "surface_simd-inl.h"

HWY_BEFORE_NAMESPACE();
namespace gabor::detail::HWY_NAMESPACE {

float Evaluate3D(const Lattice3D& l, const Job3D& job, Scratch3D& scratch, FilterStats* stats) {
    return Evaluate3DImpl(l, job, scratch, stats);
}

}  // namespace gabor::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace gabor::detail {

HWY_EXPORT(Evaluate3D);

float evaluate3D(const Lattice3D& lattice, const Job3D& job, FilterStats* stats) {
    thread_local Scratch3D scratch;
    return HWY_DYNAMIC_DISPATCH(Evaluate3D)(lattice, job, scratch, stats);
}

}  // namespace gabor::detail

#endif  // HWY_ONCE
