// SIMD path of filtered evaluation (Highway, dynamic dispatch): the impulses around the point
// come from the noise's own vectorised neighbourhood gathering, and the filtered kernels are
// summed in vector lanes. Wider supports than the gatherer reaches use the scalar walk.

// As in noise_fast.cpp: no implicit FMA contraction, so the cuts decide exactly as the scalar
// walk does for the same offsets.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=off")
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "filtered_noise_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>

#include "filtered_noise_internal.h"
#include "gabor/filter.h"
#include "neighbourhood.h"

HWY_BEFORE_NAMESPACE();
namespace gabor::filtered::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::CappedTag<float, 16>;
using VF = hn::Vec<DF>;
using MF = hn::Mask<DF>;

// Per impulse, with d its offset and F its frequency vector: u = pi d^T Q d, t = u + pi F^T M F
// and phase = (2 pi Q A F) . d, in the same operation order as filteredCellSumScalar.
struct Terms {
    VF u, t, phase;
};

template <bool kConstantF>
HWY_INLINE Terms KernelTerms(const FootprintFilter::Coefficients& c, VF dx, VF dy,
                             const float* HWY_RESTRICT fxs, const float* HWY_RESTRICT fys) {
    const DF df;
    const VF two = hn::Set(df, 2.0f);
    Terms k;
    k.u = hn::Add(hn::Add(hn::Mul(hn::Mul(hn::Set(df, c.qxx), dx), dx),
                          hn::Mul(hn::Mul(hn::Mul(two, hn::Set(df, c.qxy)), dx), dy)),
                  hn::Mul(hn::Mul(hn::Set(df, c.qyy), dy), dy));
    if constexpr (kConstantF) {
        k.t = hn::Add(k.u, hn::Set(df, c.exponent));
        k.phase = hn::MulAdd(hn::Set(df, c.phaseX), dx, hn::Mul(hn::Set(df, c.phaseY), dy));
    } else {
        const VF fx = hn::Load(df, fxs), fy = hn::Load(df, fys);
        const VF e = hn::Add(hn::Add(hn::Mul(hn::Mul(hn::Set(df, c.mxx), fx), fx),
                                     hn::Mul(hn::Mul(hn::Mul(two, hn::Set(df, c.mxy)), fx), fy)),
                             hn::Mul(hn::Mul(hn::Set(df, c.myy), fy), fy));
        k.t = hn::Add(k.u, e);
        const VF px = hn::Add(hn::Mul(hn::Set(df, c.gxx), fx), hn::Mul(hn::Set(df, c.gxy), fy));
        const VF py = hn::Add(hn::Mul(hn::Set(df, c.gxy), fx), hn::Mul(hn::Set(df, c.gyy), fy));
        k.phase = hn::MulAdd(px, dx, hn::Mul(py, dy));
    }
    return k;
}

// Lanes inside both cuts. Padding lanes (beyond imp.count) have weight 0, so they add nothing
// even when kept; they are masked off only where kept lanes are counted.
HWY_INLINE MF InsideCuts(const FootprintFilter::Coefficients& c, const Terms& k) {
    const DF df;
    return hn::And(hn::Lt(k.u, hn::Set(df, c.cutRelative)),
                   hn::Lt(k.t, hn::Set(df, c.cutAbsolute)));
}

HWY_INLINE MF Kept(const FootprintFilter::Coefficients& c, const Terms& k, std::size_t i,
                   std::size_t count) {
    const DF df;
    return hn::And(hn::FirstN(df, i < count ? count - i : 0), InsideCuts(c, k));
}

// w exp(-t) cos(phase); t is clamped so that dropped lanes cannot overflow anything.
HWY_INLINE VF KernelValue(VF w, VF t, VF phase) {
    const DF df;
    return hn::Mul(hn::Mul(w, hn::Exp(df, hn::Neg(hn::Min(t, hn::Set(df, 80.0f))))),
                   hn::Cos(df, phase));
}

// Sum over the gathered impulses of w exp(-t) cos(phase), each lane masked by the cuts. Best
// when nearly every gathered impulse is kept (round, small footprints).
template <bool kConstantF, bool kCount>
HWY_INLINE float MaskedSumT(const FootprintFilter::Coefficients& c,
                            detail::NeighbourhoodImpulses& imp, VF sx, VF sy, int* kept) {
    const DF df;
    const std::size_t lanes = hn::Lanes(df);
    const std::size_t count = imp.count;
    std::size_t keptCount = 0;
    auto term = [&](std::size_t i) {
        const VF dx = hn::Add(hn::Load(df, imp.dx() + i), sx);
        const VF dy = hn::Add(hn::Load(df, imp.dy() + i), sy);
        const Terms k = KernelTerms<kConstantF>(c, dx, dy, imp.fx() + i, imp.fy() + i);
        MF keep;
        if constexpr (kCount) {
            keep = Kept(c, k, i, count);
            keptCount += hn::CountTrue(df, keep);
        } else {
            keep = InsideCuts(c, k);
        }
        return KernelValue(hn::IfThenElseZero(keep, hn::Load(df, imp.weight() + i)), k.t, k.phase);
    };
    // Two independent sums: a point has only a few vectors of impulses, so latency dominates.
    VF sum0 = hn::Zero(df), sum1 = hn::Zero(df);
    std::size_t i = 0;
    for (; i + 2 * lanes <= imp.paddedCount; i += 2 * lanes) {
        sum0 = hn::Add(sum0, term(i));
        sum1 = hn::Add(sum1, term(i + lanes));
    }
    for (; i < imp.paddedCount; i += lanes) sum0 = hn::Add(sum0, term(i));
    if constexpr (kCount) *kept = static_cast<int>(keptCount);
    return hn::GetLane(hn::SumOfLanes(df, hn::Add(sum0, sum1)));
}

// The same sum in two passes: the cuts first, compacting (w, t, phase) of the kept impulses in
// place (into the weight, dx and dy arrays; a store at n <= i only overwrites lanes already
// read), then exp and cos over the kept ones only. Best when the cuts drop many (long, thin
// footprints, whose ellipse fills little of the gathered disc, or kernels cut by K').
template <bool kConstantF>
HWY_INLINE float CompactedSumT(const FootprintFilter::Coefficients& c,
                               detail::NeighbourhoodImpulses& imp, VF sx, VF sy, int* kept) {
    const DF df;
    const std::size_t lanes = hn::Lanes(df);
    const std::size_t count = imp.count;
    float* HWY_RESTRICT w = imp.weight();
    float* HWY_RESTRICT t = imp.dx();
    float* HWY_RESTRICT phase = imp.dy();
    std::size_t n = 0;
    for (std::size_t i = 0; i < imp.paddedCount; i += lanes) {
        const VF dx = hn::Add(hn::Load(df, imp.dx() + i), sx);
        const VF dy = hn::Add(hn::Load(df, imp.dy() + i), sy);
        const VF weight = hn::Load(df, w + i);
        const Terms k = KernelTerms<kConstantF>(c, dx, dy, imp.fx() + i, imp.fy() + i);
        const MF keep = Kept(c, k, i, count);
        hn::StoreU(hn::Compress(weight, keep), df, w + n);
        hn::StoreU(hn::Compress(k.t, keep), df, t + n);
        hn::StoreU(hn::Compress(k.phase, keep), df, phase + n);
        n += hn::CountTrue(df, keep);
    }
    if (kept) *kept = static_cast<int>(n);
    auto term = [&](std::size_t j) {
        const MF valid = hn::FirstN(df, n - j);
        const VF wj = hn::IfThenElseZero(valid, hn::LoadU(df, w + j));
        const VF tj = hn::IfThenElseZero(valid, hn::LoadU(df, t + j));
        return KernelValue(wj, tj, hn::IfThenElseZero(valid, hn::LoadU(df, phase + j)));
    };
    VF sum0 = hn::Zero(df), sum1 = hn::Zero(df);
    std::size_t j = 0;
    for (; j + 2 * lanes <= n; j += 2 * lanes) {
        sum0 = hn::Add(sum0, term(j));
        sum1 = hn::Add(sum1, term(j + lanes));
    }
    for (; j < n; j += lanes) sum0 = hn::Add(sum0, term(j));
    return hn::GetLane(hn::SumOfLanes(df, hn::Add(sum0, sum1)));
}

template <bool kConstantF>
HWY_INLINE float MaskedSumCounted(const FootprintFilter::Coefficients& c,
                                  detail::NeighbourhoodImpulses& imp, VF sx, VF sy, int* kept) {
    return kept ? MaskedSumT<kConstantF, true>(c, imp, sx, sy, kept)
                : MaskedSumT<kConstantF, false>(c, imp, sx, sy, kept);
}

// The sum over gathered impulses whose offsets are from a point (sx, sy) away from the one
// filtered: d = (dx + sx, dy + sy). Both sums are exact; `compact` only chooses the faster.
// Stores the number of kernels kept in *kept unless it is null.
float FilteredSum(const FootprintFilter::Coefficients& c, detail::NeighbourhoodImpulses& imp,
                  float sx, float sy, bool compact, int* kept) {
    const DF df;
    const VF vx = hn::Set(df, sx), vy = hn::Set(df, sy);
    if (c.constantFrequency) {
        return compact ? CompactedSumT<true>(c, imp, vx, vy, kept)
                       : MaskedSumCounted<true>(c, imp, vx, vy, kept);
    }
    return compact ? CompactedSumT<false>(c, imp, vx, vy, kept)
                   : MaskedSumCounted<false>(c, imp, vx, vy, kept);
}

}  // namespace gabor::filtered::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace gabor {
namespace filtered {

HWY_EXPORT(FilteredSum);

// The gatherer's widest neighbourhood: 9 x 9 cells. Measured: up to there one square gather
// (culling cells beyond the support's disc) beats walking the ellipse cell by cell, even for
// 10:1 footprints, because each cell gathered alone costs a call and a vector of seeds.
constexpr int kMaxGatherExtent = 4;

}  // namespace filtered

float evaluateFiltered(const GaborNoise& noise, glm::vec2 x, const FootprintFilter& fp,
                       FilterStats* stats) {
    if (fp.mode() != FootprintFilter::Mode::Filtered || !usablePoint(x, noise.radius())) {
        return evaluateFilteredScalar(noise, x, fp, stats);
    }
    const float r = noise.radius();
    const glm::dvec2 h = fp.supportHalfExtent();
    detail::NeighbourhoodImpulses& imp = detail::threadNeighbourhood();
    // Cells -e..e around x's cell cover x +- h whenever e >= h / r.
    int extent = static_cast<int>(std::ceil(std::max(h.x, h.y) / r));
    if (extent > filtered::kMaxGatherExtent) {
        // A support wider than the gatherer's square: walk the cells the ellipse meets, row by
        // row, gathering each cell alone (around its own centre) and shifting its offsets.
        int cells = 0, impulses = 0, kept = 0;
        const float inf = std::numeric_limits<float>::infinity();
        auto cellSum = [&](glm::ivec2 cell, float ox, float oy) {
            const glm::vec2 centre = (glm::vec2(cell) + 0.5f) * r;
            detail::gatherNeighbourhood(noise, centre, inf, imp, 0);
            // The gatherer's offsets are from `centre`, at fraction frac' of its cell; x is
            // (ox, oy) from the cell's corner, so d = gathered + (ox - frac', oy - frac') r.
            const glm::vec2 cc = centre / r;
            const glm::vec2 fracC = cc - glm::floor(cc);
            int k = 0;
            const float s = HWY_DYNAMIC_DISPATCH(filtered::FilteredSum)(
                fp.coefficients(), imp, (ox - fracC.x) * r, (oy - fracC.y) * r, true, &k);
            ++cells;
            impulses += static_cast<int>(imp.count);
            kept += k;
            return s;
        };
        const float sum = forEachSupportCell(noise, x, fp, cellSum);
        if (stats) *stats = FilterStats{cells, impulses, kept, fp.mode()};
        return fp.coefficients().amplitude * sum;
    }
    // A small footprint's support reaches just past r, but the 3 x 3 cells reach from x to at
    // least r + the distance to its cell's nearest side: usually enough, and then far cheaper.
    if (extent == 2) {
        const glm::vec2 xc = x / r;
        const glm::vec2 frac = xc - glm::floor(xc);
        const float reach = r * (1.0f + std::min(std::min(frac.x, 1.0f - frac.x),
                                                 std::min(frac.y, 1.0f - frac.y)));
        if (h.x <= reach && h.y <= reach) extent = 1;
    }

    // A disc around x holding the support ellipse; the gatherer keeps impulses within it, the
    // cuts then keep those within the ellipse. The margin covers float rounding of the cuts.
    const auto cull2 = static_cast<float>(fp.supportRadius2() * (1.0 + 1e-4));
    detail::gatherNeighbourhood(noise, x, cull2, imp, extent);
    int kept = 0;
    int* keptOut = stats ? &kept : nullptr;
    // The ellipse fills (minor / major axis) of the disc: when that is well below 1, or the
    // amplitude cut is likely to drop kernels (K'max below 0.2 K, log -1.6), compacting first
    // saves exp and cos on dropped lanes; otherwise one masked pass is cheaper.
    const bool compact = fp.supportAxisRatio2() < 0.49 || fp.logMaxAmplitudeRatio() < -1.6;
    const float sum = HWY_DYNAMIC_DISPATCH(filtered::FilteredSum)(fp.coefficients(), imp, 0.0f,
                                                                  0.0f, compact, keptOut);
    if (stats) {
        const int side = 2 * extent + 1;
        *stats = FilterStats{side * side, static_cast<int>(imp.count), kept, fp.mode()};
    }
    return fp.coefficients().amplitude * sum;
}

}  // namespace gabor

#endif  // HWY_ONCE
