// SIMD paths of the 2D noise's value and gradient (Highway, dynamic dispatch): the impulses are
// gathered by the same neighbourhood gatherer as evaluate() and the filtered disc route (so the
// same kernels are kept), and each kept kernel adds its value and both derivatives in lanes.
// The sine beside the cosine is sin(2 pi c) = cos(2 pi (c - 1/4)), the same polynomial.

// As in noise_fast.cpp: no implicit FMA contraction, so the cuts decide exactly as the scalar
// references do for the same offsets.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=off")
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "gradient_fast.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "filtered_noise_internal.h"
#include "gabor/gradient.h"
#include "noise_simd-inl.h"

HWY_BEFORE_NAMESPACE();
namespace gabor::relief::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace dn = gabor::detail::HWY_NAMESPACE;

using DF = dn::DF;
using VF = dn::VF;
using MF = dn::MF;
using Coefficients = FootprintFilter::Coefficients;

// sin(2 pi c) for c in turns: cos(2 pi (c - 1/4)).
HWY_INLINE VF SinTurns(VF c) {
    return dn::CosTurns(hn::Sub(c, hn::Set(DF(), 0.25f)));
}

HWY_INLINE ValueGradient2 Reduce(VF v, VF gx, VF gy) {
    const DF df;
    return {hn::GetLane(hn::SumOfLanes(df, v)),
            {hn::GetLane(hn::SumOfLanes(df, gx)), hn::GetLane(hn::SumOfLanes(df, gy))}};
}

// K-free sums over gathered impulses (cut at r already) of w e cos and its gradient
// w e (-2 pi a^2 d cos - 2 pi F sin).
template <NoiseType kType>
HWY_INLINE ValueGradient2 UnfilteredSums(const detail::NoiseConstants& k,
                                         detail::NeighbourhoodImpulses& imp) {
    const DF df;
    const std::size_t lanes = hn::Lanes(df);
    const VF minusPiA2 = hn::Set(df, -k.piA2);
    const VF minusTwoPiA2 = hn::Set(df, -2.0f * k.piA2);
    const VF minusTwoPi = hn::Set(df, -dn::kTwoPi);
    const VF one = hn::Set(df, 1.0f), invR2 = hn::Set(df, k.invR2);
    const VF fourInvR2 = hn::Set(df, 4.0f * k.invR2);
    VF v = hn::Zero(df), gx = hn::Zero(df), gy = hn::Zero(df);
    for (std::size_t i = 0; i < dn::PaddedToLanes(imp.count); i += lanes) {
        const VF x = hn::Load(df, imp.dx() + i), y = hn::Load(df, imp.dy() + i);
        VF fx, fy;
        dn::FrequencyOf<kType>(k, hn::Load(df, imp.fx() + i), hn::Load(df, imp.fy() + i), fx, fy);
        const VF d2 = hn::Add(hn::Mul(x, x), hn::Mul(y, y));
        const VF turns = hn::MulAdd(fx, x, hn::Mul(fy, y));
        const VF we =
            hn::Mul(hn::Load(df, imp.weight() + i), dn::ExpNonPositive(hn::Mul(minusPiA2, d2)));
        const VF c = dn::CosTurns(turns), s = SinTurns(turns);
        // As evaluateWithGradientScalar: the envelope's radial factor and the window W.
        VF radial = minusTwoPiA2, window = one;
        if (k.smooth) {
            const VF m = dn::WindowComplement(hn::Mul(d2, invR2));
            window = hn::Mul(m, m);
            radial = hn::Mul(m, hn::MulSub(m, minusTwoPiA2, fourInvR2));
        }
        const VF sine = hn::Mul(window, s);
        v = hn::MulAdd(hn::Mul(we, window), c, v);
        gx = hn::MulAdd(
            we, hn::MulAdd(hn::Mul(radial, x), c, hn::Mul(hn::Mul(minusTwoPi, fx), sine)), gx);
        gy = hn::MulAdd(
            we, hn::MulAdd(hn::Mul(radial, y), c, hn::Mul(hn::Mul(minusTwoPi, fy), sine)), gy);
    }
    return Reduce(v, gx, gy);
}

template <NoiseType kType>
HWY_INLINE ValueGradient2 UnfilteredPointT(const detail::NoiseConstants& k, glm::vec2 x) {
    detail::NeighbourhoodImpulses& imp = detail::threadNeighbourhood();
    dn::GatherRaw<kType>(k, x, k.r2, 1, imp);
    const ValueGradient2 s = UnfilteredSums<kType>(k, imp);
    return {k.K * s.value, k.K * s.gradient};
}

ValueGradient2 UnfilteredGradientPoint(const detail::NoiseConstants& k, glm::vec2 x) {
    switch (k.type) {
        case NoiseType::Anisotropic:
            return UnfilteredPointT<NoiseType::Anisotropic>(k, x);
        case NoiseType::Isotropic:
            return UnfilteredPointT<NoiseType::Isotropic>(k, x);
        case NoiseType::BandLimited:
            return UnfilteredPointT<NoiseType::BandLimited>(k, x);
    }
    return {};
}

// u = pi d^T Q d in the scalar walk's operation order (as filtered_noise_simd.cpp's Envelope).
HWY_INLINE VF EnvelopeExponent(const Coefficients& c, VF dx, VF dy) {
    const DF df;
    const VF two = hn::Set(df, 2.0f);
    return hn::Add(hn::Add(hn::Mul(hn::Mul(hn::Set(df, c.qxx), dx), dx),
                           hn::Mul(hn::Mul(hn::Mul(two, hn::Set(df, c.qxy)), dx), dy)),
                   hn::Mul(hn::Mul(hn::Set(df, c.qyy), dy), dy));
}

// K'-free sums over the impulses gathered within the support's disc, each cut exactly (u and t)
// as filteredCellSumScalar cuts it: w e^-t cos(phase) and w e^-t (-2 pi Q d cos - G F sin).
template <NoiseType kType>
HWY_INLINE ValueGradient2 FilteredSums(const detail::NoiseConstants& k, const Coefficients& c,
                                       detail::NeighbourhoodImpulses& imp) {
    const DF df;
    const std::size_t lanes = hn::Lanes(df);
    const VF two = hn::Set(df, 2.0f), minusTwo = hn::Set(df, -2.0f);
    const VF qxx = hn::Set(df, c.qxx), qxy = hn::Set(df, c.qxy), qyy = hn::Set(df, c.qyy);
    const VF invTwoPi = hn::Set(df, 0.159154943091895336f);
    const VF one = hn::Set(df, 1.0f), windowScale = hn::Set(df, c.window);
    const VF twoWindowScale = hn::Set(df, 2.0f * c.window);
    VF v = hn::Zero(df), gx = hn::Zero(df), gy = hn::Zero(df);
    for (std::size_t i = 0; i < dn::PaddedToLanes(imp.count); i += lanes) {
        const VF dx = hn::Load(df, imp.dx() + i), dy = hn::Load(df, imp.dy() + i);
        const VF u = EnvelopeExponent(c, dx, dy);
        VF t, px, py;
        if constexpr (kType == NoiseType::Anisotropic) {
            t = hn::Add(u, hn::Set(df, c.exponent));
            px = hn::Set(df, c.phaseX);
            py = hn::Set(df, c.phaseY);
        } else {
            VF fx, fy;
            dn::FrequencyOf<kType>(k, hn::Load(df, imp.fx() + i), hn::Load(df, imp.fy() + i), fx,
                                   fy);
            const VF e =
                hn::Add(hn::Add(hn::Mul(hn::Mul(hn::Set(df, c.mxx), fx), fx),
                                hn::Mul(hn::Mul(hn::Mul(two, hn::Set(df, c.mxy)), fx), fy)),
                        hn::Mul(hn::Mul(hn::Set(df, c.myy), fy), fy));
            t = hn::Add(u, e);
            px = hn::Add(hn::Mul(hn::Set(df, c.gxx), fx), hn::Mul(hn::Set(df, c.gxy), fy));
            py = hn::Add(hn::Mul(hn::Set(df, c.gxy), fx), hn::Mul(hn::Set(df, c.gyy), fy));
        }
        const MF keep =
            hn::And(hn::Lt(u, hn::Set(df, c.cutRelative)), hn::Lt(t, hn::Set(df, c.cutAbsolute)));
        const VF w = hn::IfThenElseZero(keep, hn::Load(df, imp.weight() + i));
        const VF we = hn::Mul(w, dn::ExpNonPositive(hn::Neg(hn::Min(t, hn::Set(df, 80.0f)))));
        const VF turns = hn::Mul(hn::MulAdd(px, dx, hn::Mul(py, dy)), invTwoPi);
        const VF cs = dn::CosTurns(turns), sn = SinTurns(turns);
        const VF qdx = hn::MulAdd(qxx, dx, hn::Mul(qxy, dy));
        const VF qdy = hn::MulAdd(qxy, dx, hn::Mul(qyy, dy));
        // As filteredCellGradientScalar: the smooth window W(u / ln 20) = m^2 and its gradient.
        VF radial = minusTwo, sine = sn, window = one;
        if (c.window > 0.0f) {
            const VF m = dn::WindowComplement(hn::Mul(u, windowScale));
            window = hn::Mul(m, m);
            radial = hn::Mul(hn::Mul(minusTwo, m), hn::Add(m, twoWindowScale));
            sine = hn::Mul(window, sn);
        }
        v = hn::MulAdd(hn::Mul(we, window), cs, v);
        gx = hn::MulAdd(we, hn::MulSub(hn::Mul(radial, qdx), cs, hn::Mul(px, sine)), gx);
        gy = hn::MulAdd(we, hn::MulSub(hn::Mul(radial, qdy), cs, hn::Mul(py, sine)), gy);
    }
    return Reduce(v, gx, gy);
}

template <NoiseType kType>
HWY_INLINE ValueGradient2 FilteredPointT(const detail::NoiseConstants& k, const Coefficients& c,
                                         glm::vec2 x, float cull2, int extent) {
    detail::NeighbourhoodImpulses& imp = detail::threadNeighbourhood();
    dn::GatherRaw<kType>(k, x, cull2, extent, imp);
    return FilteredSums<kType>(k, c, imp);
}

ValueGradient2 FilteredGradientPoint(const detail::NoiseConstants& k, const Coefficients& c,
                                     glm::vec2 x, float cull2, int extent) {
    switch (k.type) {
        case NoiseType::Anisotropic:
            return FilteredPointT<NoiseType::Anisotropic>(k, c, x, cull2, extent);
        case NoiseType::Isotropic:
            return FilteredPointT<NoiseType::Isotropic>(k, c, x, cull2, extent);
        case NoiseType::BandLimited:
            return FilteredPointT<NoiseType::BandLimited>(k, c, x, cull2, extent);
    }
    return {};
}

}  // namespace gabor::relief::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace gabor {
namespace relief {

HWY_EXPORT(UnfilteredGradientPoint);
HWY_EXPORT(FilteredGradientPoint);

// The gatherer's widest neighbourhood (9 x 9 cells); wider supports take the scalar walk.
constexpr int kMaxGradientExtent = 4;

}  // namespace relief

ValueGradient2 evaluateWithGradient(const GaborNoise& noise, glm::vec2 x) {
    if (!usablePoint(x, noise.radius())) return {};
    return HWY_DYNAMIC_DISPATCH(relief::UnfilteredGradientPoint)(detail::noiseConstants(noise), x);
}

ValueGradient2 evaluateFilteredWithGradient(const GaborNoise& noise, glm::vec2 x,
                                            const FootprintFilter& fp) {
    if (!usablePoint(x, noise.radius()) || fp.mode() == FootprintFilter::Mode::Mean) return {};
    if (fp.mode() == FootprintFilter::Mode::Unfiltered) return evaluateWithGradient(noise, x);
    // The extent as evaluateFiltered's disc route chooses it: cells -e..e around x's cell cover
    // x +- h whenever e >= h / r, and the 3 x 3 cells often reach past a small footprint's h.
    const double r = noise.radius();
    const glm::dvec2 h2 = fp.supportHalfExtent2();
    const double reach2 = std::max(h2.x, h2.y);
    int extent = 1;
    while (extent <= relief::kMaxGradientExtent && reach2 > extent * extent * r * r)
        ++extent;
    if (extent > relief::kMaxGradientExtent) {
        return evaluateFilteredWithGradientScalar(noise, x, fp);
    }
    if (extent == 2) {
        const float rf = noise.radius();
        const glm::vec2 xc = x / rf;
        const glm::vec2 frac = xc - glm::floor(xc);
        const double reach =
            r * (1.0f + std::min(std::min(frac.x, 1.0f - frac.x), std::min(frac.y, 1.0f - frac.y)));
        if (h2.x <= reach * reach && h2.y <= reach * reach) extent = 1;
    }
    const auto cull2 = static_cast<float>(fp.supportRadius2() * (1.0 + 1e-4));
    const ValueGradient2 s = HWY_DYNAMIC_DISPATCH(relief::FilteredGradientPoint)(
        detail::noiseConstants(noise), fp.coefficients(), x, cull2, extent);
    const float A = fp.coefficients().amplitude;
    return {A * s.value, A * s.gradient};
}

}  // namespace gabor

#endif  // HWY_ONCE
