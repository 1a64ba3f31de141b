// Internal to noise/: the SIMD entry point of the surface and sliced noise's value and gradient
// (surface_gradient_fast.cpp), the same jobs (Job3D) as the value's fast path.
#pragma once

#include "gabor/gradient.h"
#include "solid_internal.h"
#include "surface_simd.h"

namespace gabor::detail {

// The job's value and its gradient in the job's tangent plane, as a world vector (t, b, n must
// be the job's orthonormal frame; the solid kind's gradient is projected onto that plane).
ValueGradient3 evaluate3DGradient(const Lattice3D& lattice, const Job3D& job);

}  // namespace gabor::detail
