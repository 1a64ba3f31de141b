// The smooth window of the kernel envelope (internal to noise/): W(s) = (1 - s)^2 for s < 1
// and 0 beyond, s = d^2 / r^2 for an unfiltered kernel and u / ln 20 for a filtered one (u its
// envelope exponent, so s = 1 on the filtered envelope's own 5% ellipse, the unfiltered r at
// J = 0). W and dW/ds = -2 (1 - s) vanish at s = 1: the kernel and its gradient are continuous.
#pragma once

#include <algorithm>

#include "gabor/params.h"

namespace gabor::detail {

// -ln 0.05 = ln 20: the envelope exponent pi a^2 r^2 at the truncation radius.
inline constexpr float kWindowExponent = 2.995732273553991f;
inline constexpr float kInverseWindowExponent = 1.0f / kWindowExponent;

// 1 - s clamped at 0, the factor both W and dW/ds are made of.
inline float windowComplement(float s) {
    return std::max(1.0f - s, 0.0f);
}

inline bool smoothWindow(const GaborParams& p) {
    return p.window == Window::Smooth;
}

}  // namespace gabor::detail
