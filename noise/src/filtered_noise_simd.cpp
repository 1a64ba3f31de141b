// SIMD path of filtered evaluation (Highway, dynamic dispatch), one pass per point: the cells
// the support ellipse meets are culled by the ellipse itself (the exact minimum of x^T Q x over
// each cell), their impulses drawn in vector lanes with the noise's own generator, cut at once,
// and only the survivors kept for exp and cos. The scalar walk (filtered_noise.cpp) is the
// reference: both keep the same kernels, up to the float rounding of each kernel's F.

// As in noise_fast.cpp: no implicit FMA contraction, so the cuts decide exactly as the scalar
// walk does for the same offsets.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=off")
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "filtered_noise_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "filtered_noise_internal.h"
#include "gabor/filter.h"
#include "neighbourhood.h"
#include "noise_simd-inl.h"  // also GABOR_ALWAYS_INLINE

HWY_BEFORE_NAMESPACE();
namespace gabor::filtered::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace dn = gabor::detail::HWY_NAMESPACE;

using DF = dn::DF;
using DI = dn::DI;
using VF = dn::VF;
using MF = dn::MF;
using Coefficients = FootprintFilter::Coefficients;

// The smallest pi d^T Q d over each cell's impulses, for cells whose corner is (ox, oy) cells
// from the point (d = x - impulse spans [(o - 1) r, o r] on each axis), lowered by a bound on
// the float rounding of u as the cut computes it, so that no kept impulse is in a culled cell.
// The minimum of a positive definite form over a box not holding 0 lies on an edge, where it
// is a 1D parabola: clamp its vertex to the edge.
HWY_INLINE VF CellMinimum(const Coefficients& c, VF ox, VF oy, VF r, VF invQxx, VF invQyy) {
    const DF df;
    const VF one = hn::Set(df, 1.0f), two = hn::Set(df, 2.0f);
    const VF qxx = hn::Set(df, c.qxx), qxy = hn::Set(df, c.qxy), qyy = hn::Set(df, c.qyy);
    const VF x0 = hn::Mul(hn::Sub(ox, one), r), x1 = hn::Mul(ox, r);
    const VF y0 = hn::Mul(hn::Sub(oy, one), r), y1 = hn::Mul(oy, r);
    auto form = [&](VF x, VF y) {
        return hn::Add(
            hn::Add(hn::Mul(hn::Mul(qxx, x), x), hn::Mul(hn::Mul(hn::Mul(two, qxy), x), y)),
            hn::Mul(hn::Mul(qyy, y), y));
    };
    const VF negQxy = hn::Neg(qxy);
    auto alongY = [&](VF x) {  // the edge at this x
        return form(x, hn::Clamp(hn::Mul(hn::Mul(negQxy, x), invQyy), y0, y1));
    };
    auto alongX = [&](VF y) {
        return form(hn::Clamp(hn::Mul(hn::Mul(negQxy, y), invQxx), x0, x1), y);
    };
    VF m = hn::Min(hn::Min(alongY(x0), alongY(x1)), hn::Min(alongX(y0), alongX(y1)));
    const VF zero = hn::Zero(df);
    const MF inside = hn::And(hn::And(hn::Le(x0, zero), hn::Ge(x1, zero)),
                              hn::And(hn::Le(y0, zero), hn::Ge(y1, zero)));
    m = hn::IfThenElse(inside, zero, m);
    // u as the cut computes it differs from the exact form by a few float roundings of its
    // terms; bound them by the terms' absolute sum at the cell's farthest corner.
    const VF X = hn::Max(hn::Abs(x0), hn::Abs(x1)), Y = hn::Max(hn::Abs(y0), hn::Abs(y1));
    const VF terms = hn::Add(
        hn::Add(hn::Mul(hn::Mul(qxx, X), X), hn::Mul(hn::Mul(hn::Mul(two, hn::Abs(qxy)), X), Y)),
        hn::Mul(hn::Mul(qyy, Y), Y));
    return hn::NegMulAdd(hn::Set(df, 4e-6f), terms, m);
}

// u = pi d^T Q d in the scalar walk's operation order: dx (qxx dx + 2 qxy dy) + (qyy dy) dy.
HWY_INLINE VF Envelope(const Coefficients& c, VF dx, VF dy) {
    const DF df;
    const VF inner =
        hn::Add(hn::Mul(hn::Set(df, c.qxx), dx), hn::Mul(hn::Set(df, 2.0f * c.qxy), dy));
    return hn::Add(hn::Mul(dx, inner), hn::Mul(hn::Mul(hn::Set(df, c.qyy), dy), dy));
}

using dn::KernelValue;

// The weight w times the smooth window (1 - min(u / ln 20, 1))^2 of the kernel's envelope
// exponent u when the noise has one (as filteredCellSumScalar), else w.
HWY_INLINE VF Windowed(const Coefficients& c, VF w, VF u) {
    if (c.window == 0.0f) return w;
    const VF m = dn::WindowComplement(hn::Mul(u, hn::Set(DF(), c.window)));
    return hn::Mul(w, hn::Mul(m, m));
}

// w exp(-t) cos(2 pi turns) for t >= 0 (ExpNonPositive clamps the exponent, so lanes cut away
// with w = 0 stay 0 however large their t).
HWY_INLINE VF KernelValueTurns(VF w, VF t, VF turns) {
    return hn::Mul(hn::Mul(w, dn::ExpNonPositive(hn::Neg(t))), dn::CosTurns(turns));
}

// Sum of w exp(-t) cos(phase) over [0, n) of compacted arrays (read up to the next vector), the
// phase in radians, or in turns when kTurns.
template <bool kTurns>
HWY_INLINE float SumKept(const float* HWY_RESTRICT w, const float* HWY_RESTRICT t,
                         const float* HWY_RESTRICT phase, std::size_t n) {
    const DF df;
    return dn::SumVectors(n, [&](std::size_t j) GABOR_ALWAYS_INLINE {
        const MF valid = hn::FirstN(df, n - j);
        const VF wj = hn::IfThenElseZero(valid, hn::LoadU(df, w + j));
        const VF tj = hn::IfThenElseZero(valid, hn::LoadU(df, t + j));
        const VF pj = hn::IfThenElseZero(valid, hn::LoadU(df, phase + j));
        if constexpr (kTurns) return KernelValueTurns(wj, tj, pj);
        return KernelValue(wj, tj, pj);
    });
}

// Per-point constants of the isotropic and band-limited kernels' amplitude exponent and phase,
// scaled so that the per-kernel work is least: pi M times F0^2 and 2 pi Q A times F0 / (2 pi)
// for isotropic noise (F is F0 times a unit direction, so the kernels need the direction
// alone), times 1 and 1 / (2 pi) for band-limited noise; the phase in turns, as CosTurns
// takes it.
struct VaryingCoefficients {
    float mxx, m2xy, myy;  // pi M (scaled), 2 mxy
    float gxx, gxy, gyy;   // Q A (scaled)
};

template <NoiseType kType>
VaryingCoefficients MakeVaryingCoefficients(const detail::NoiseConstants& k,
                                            const Coefficients& c) {
    constexpr float kInvTwoPi = 0.159154943091895336f;
    const float m = kType == NoiseType::Isotropic ? k.F0 * k.F0 : 1.0f;
    const float g = kType == NoiseType::Isotropic ? k.F0 * kInvTwoPi : kInvTwoPi;
    return {m * c.mxx, 2.0f * m * c.mxy, m * c.myy, g * c.gxx, g * c.gxy, g * c.gyy};
}

// t = u + pi F^T M F and the phase (Q A F) . d in turns of an isotropic or band-limited kernel
// with envelope exponent u, offset d and raw draws (angle, frequency). Not the scalar walk's
// operation order for t: the amplitude cut may flip a kernel on its edge, where it weighs
// minAmplitude K at most (the tests bound such flips).
template <NoiseType kType>
HWY_INLINE void VaryingTerms(const VaryingCoefficients& v, VF u, VF dx, VF dy, VF angle, VF freq,
                             VF& t, VF& turns) {
    const DF df;
    VF fx, fy;
    dn::SinCos(angle, fy, fx);
    if constexpr (kType == NoiseType::BandLimited) {
        fx = hn::Mul(freq, fx);
        fy = hn::Mul(freq, fy);
    }
    const VF e = hn::Add(
        hn::Mul(fx, hn::Add(hn::Mul(hn::Set(df, v.mxx), fx), hn::Mul(hn::Set(df, v.m2xy), fy))),
        hn::Mul(hn::Mul(hn::Set(df, v.myy), fy), fy));
    t = hn::Add(u, e);
    const VF gx = hn::MulAdd(hn::Set(df, v.gxx), dx, hn::Mul(hn::Set(df, v.gxy), dy));
    const VF gy = hn::MulAdd(hn::Set(df, v.gxy), dx, hn::Mul(hn::Set(df, v.gyy), dy));
    turns = hn::MulAdd(fx, gx, hn::Mul(fy, gy));
}

// Isotropic and band-limited kernels gathered by the envelope's pre-cut alone, with their raw
// frequency draws: their F, the exact cuts, then exp and cos over [0, n), the dropped lanes
// masked (this order is for footprints whose cuts drop few of the gathered kernels).
template <NoiseType kType>
HWY_INLINE float SumVaryingF(const detail::NoiseConstants& k, const Coefficients& c,
                             detail::NeighbourhoodImpulses& imp, std::size_t n, int& kept) {
    const DF df;
    const VF cutRelative = hn::Set(df, c.cutRelative), cutAbsolute = hn::Set(df, c.cutAbsolute);
    const VaryingCoefficients v = MakeVaryingCoefficients<kType>(k, c);
    return dn::SumVectors(n, [&](std::size_t i) GABOR_ALWAYS_INLINE {
        const VF x = hn::Load(df, imp.dx() + i), y = hn::Load(df, imp.dy() + i);
        const VF u = Envelope(c, x, y);
        VF t, turns;
        VaryingTerms<kType>(v, u, x, y, hn::Load(df, imp.fx() + i), hn::Load(df, imp.fy() + i), t,
                            turns);
        const MF keep =
            hn::And(hn::FirstN(df, n - i), hn::And(hn::Lt(u, cutRelative), hn::Lt(t, cutAbsolute)));
        kept += static_cast<int>(hn::CountTrue(df, keep));
        const VF w = Windowed(c, hn::Load(df, imp.weight() + i), u);
        return KernelValueTurns(hn::IfThenElseZero(keep, w), t, turns);
    });
}

// Cells that the support ellipse meets, waiting to be drawn: absolute coordinates and the
// point's offset from each cell's corner, in cell units (as the scalar walk forms it).
struct LiveCells {
    static constexpr std::size_t kCells = 256;
    static constexpr std::size_t kSlack = 2 * detail::kMaxLanes;
    HWY_ALIGN std::int32_t ix[kCells + kSlack];
    HWY_ALIGN std::int32_t iy[kCells + kSlack];
    HWY_ALIGN float ox[kCells + kSlack];
    HWY_ALIGN float oy[kCells + kSlack];
    HWY_ALIGN std::uint32_t seeds[kCells + kSlack];
    std::size_t n = 0;
};

// Impulses held between cuts before their kernels are summed (bounded scratch for any support;
// the buffer is flushed before a cell that might not fit, so it must exceed the largest cell).
constexpr std::size_t kFlushImpulses = 4096;

struct PointState {
    const detail::NoiseConstants& k;
    const Coefficients& c;
    detail::NeighbourhoodImpulses& imp;
    float uLimit;  // the pre-cut on u: no kernel with a larger u survives both cuts
    // Isotropic and band-limited noise: pi F^T M F = |F|^2 (mean + amp cos(2 w - phi)) for F
    // at angle w; the pre-cut bounds it from below with a cheap cosine.
    float eMean = 0.0f, eAmp = 0.0f, ePhi = 0.0f, eSlack = 0.0f;
    float cutLoose = 0.0f;       // cutAbsolute, loosened by the rounding of u + that bound
    bool boundExponent = false;  // whether the exponents spread enough for the bound to pay
    float sum = 0.0f;
    std::size_t n = 0;  // impulses waiting in imp
    int cells = 0, impulses = 0, kept = 0;
};

// Kept out of line: inlined into the drawing loop, its exp and cos constants would take the
// registers that loop needs.
template <NoiseType kType>
HWY_NOINLINE void Flush(PointState& s) {
    if (s.n == 0) return;
    if constexpr (kType == NoiseType::Anisotropic) {
        s.kept += static_cast<int>(s.n);
        s.sum += SumKept<false>(s.imp.weight(), s.imp.dx(), s.imp.dy(), s.n);
    } else {
        const std::size_t padded =
            (s.n + detail::kMaxLanes - 1) / detail::kMaxLanes * detail::kMaxLanes;
        for (float* a : {s.imp.dx(), s.imp.dy(), s.imp.weight(), s.imp.fx(), s.imp.fy()}) {
            dn::ZeroTail(a, s.n, padded);
        }
        s.sum += SumVaryingF<kType>(s.k, s.c, s.imp, s.n, s.kept);
    }
    s.n = 0;
}

// A lower bound of pi F^T M F from the raw draws of an impulse's angle (and frequency), without
// its sine and cosine: cos(x) for x reduced to [-pi, pi] by its Taylor polynomial to x^10, whose
// error there is below pi^12 / 12! = 0.0019 (bounded by 0.003 here), and the float rounding of
// the exact exponent (eSlack) taken off.
template <NoiseType kType>
HWY_INLINE VF ExponentLowerBound(const PointState& s, VF angle, VF freq) {
    const DF df;
    const VF f2 =
        kType == NoiseType::BandLimited ? hn::Mul(freq, freq) : hn::Set(df, s.k.F0 * s.k.F0);
    VF x = hn::Sub(hn::Add(angle, angle), hn::Set(df, s.ePhi));
    x = hn::NegMulAdd(dn::RoundSmall(hn::Mul(x, hn::Set(df, 0.15915494309189535f))),
                      hn::Set(df, 6.283185307179586f), x);
    const VF z = hn::Mul(x, x);
    VF p = hn::MulAdd(z, hn::Set(df, -1.0f / 3628800.0f), hn::Set(df, 1.0f / 40320.0f));
    p = hn::MulAdd(z, p, hn::Set(df, -1.0f / 720.0f));
    p = hn::MulAdd(z, p, hn::Set(df, 1.0f / 24.0f));
    p = hn::MulAdd(z, p, hn::Set(df, -0.5f));
    p = hn::MulAdd(z, p, hn::Set(df, 1.0f));
    const VF cosLow = hn::Sub(p, hn::Set(df, 0.003f));
    const VF e = hn::Mul(f2, hn::MulAdd(hn::Set(df, s.eAmp), cosLow, hn::Set(df, s.eMean)));
    return hn::Sub(e, hn::Set(df, s.eSlack));
}

// Keeps the candidate cells (lanes `valid`) that the support ellipse meets: those where the
// smallest u over the cell is below the pre-cut.
HWY_INLINE void CullCells(const PointState& s, LiveCells& live, hn::Vec<DI> ix, hn::Vec<DI> iy,
                          VF ox, VF oy, MF valid) {
    const DF df;
    const Coefficients& c = s.c;
    const VF r = hn::Set(df, s.k.r);
    const VF invQxx = hn::Set(df, 1.0f / c.qxx), invQyy = hn::Set(df, 1.0f / c.qyy);
    const dn::KeptLanes kept(
        hn::And(valid, hn::Lt(CellMinimum(c, ox, oy, r, invQxx, invQyy), hn::Set(df, s.uLimit))));
    // The seeds now, in parallel with the culling, rather than after it on the critical path.
    const dn::DU du;
    kept.append(dn::CellSeedsV(s.k, hn::BitCast(du, ix), hn::BitCast(du, iy)), live.seeds + live.n);
    kept.append(ix, live.ix + live.n);
    kept.append(iy, live.iy + live.n);
    kept.append(ox, live.ox + live.n);
    kept.append(oy, live.oy + live.n);
    live.n += kept.count();
}

// Isotropic and band-limited impulses that passed the envelope's pre-cut on their position
// alone, waiting for their weight and frequency draws (made from their stream state). It is
// drained before a cell that might not fit, so it must hold the largest cell and a vector:
// at kMaxImpulsesPerKernel a cell holds at most 1024 / pi + 12 sqrt(1024 / pi) + 16 = 559.
struct StagedImpulses {
    static constexpr std::size_t kSize = 1024;
    static_assert(kMaxImpulsesPerKernel <= 1024);
    HWY_ALIGN float dx[kSize + detail::kMaxLanes];
    HWY_ALIGN float dy[kSize + detail::kMaxLanes];
    HWY_ALIGN std::uint32_t state[kSize + detail::kMaxLanes];
    std::size_t n = 0;
};

// The staged impulses' remaining draws (as DrawCellImpulses makes them), the exponent's
// pre-cut where it pays, and the survivors appended for SumVaryingF.
template <NoiseType kType, bool kBoundExponent>
HWY_NOINLINE void DrainStaged(PointState& s, StagedImpulses& st) {
    const DF df;
    const dn::DU du;
    const std::size_t lanes = hn::Lanes(df);
    for (std::size_t i = 0; i < st.n; i += lanes) {
        if (s.n + lanes > kFlushImpulses) Flush<kType>(s);
        const MF valid = hn::FirstN(df, st.n - i);
        const dn::LaterDraws later = dn::DrawsAfterU<kType>(s.k, hn::Load(du, st.state + i));
        const VF dx = hn::Load(df, st.dx + i), dy = hn::Load(df, st.dy + i);
        const VF weight = later.weight, freq = later.freq, angle = later.angle;
        MF keep = valid;
        if constexpr (kBoundExponent) {
            const VF low = ExponentLowerBound<kType>(s, angle, freq);
            keep =
                hn::And(keep, hn::Lt(hn::Add(Envelope(s.c, dx, dy), low), hn::Set(df, s.cutLoose)));
        }
        const dn::KeptLanes kept(keep);
        kept.append(dx, s.imp.dx() + s.n);
        kept.append(dy, s.imp.dy() + s.n);
        kept.append(weight, s.imp.weight() + s.n);
        kept.append(angle, s.imp.fx() + s.n);
        if constexpr (kType == NoiseType::BandLimited) kept.append(freq, s.imp.fy() + s.n);
        s.n += kept.count();
    }
    st.n = 0;
}

// Draws the impulses of the live cells and cuts them: anisotropic kernels (one F) by both exact
// cuts, storing (w, t, phase) of the kept ones; the others in two passes: their positions and
// the envelope's pre-cut first, staging (dx, dy, stream state) of the few that pass, whose
// other draws DrainStaged then makes (most impulses of a long footprint's cells fall outside
// its thin ellipse, and so never have their weight and frequency drawn).
template <NoiseType kType, bool kBoundExponent>
HWY_INLINE void DrawCellsT(PointState& s, LiveCells& live) {
    const DF df;
    const std::size_t lanes = hn::Lanes(df);
    const detail::NoiseConstants& k = s.k;
    const Coefficients& c = s.c;
    const std::size_t n = live.n;
    live.n = 0;
    if (n == 0) return;
    HWY_ALIGN std::int32_t counts[LiveCells::kCells + LiveCells::kSlack];
    HWY_ALIGN std::uint32_t states[LiveCells::kCells + LiveCells::kSlack];
    // PoissonCounts reads seeds up to the next multiple of kMaxLanes: 0 is the empty stream.
    for (std::size_t i = n; i < n + detail::kMaxLanes; i += lanes) {
        hn::StoreU(hn::Zero(dn::DU()), dn::DU(), live.seeds + i);
    }
    dn::PoissonCounts(k, live.seeds, n, counts, states);
    s.cells += static_cast<int>(n);

    const VF r = hn::Set(df, k.r);
    const VF limit = hn::Set(df, s.uLimit);
    const VF cutRelative = hn::Set(df, c.cutRelative), cutAbsolute = hn::Set(df, c.cutAbsolute);
    StagedImpulses staged;
    for (std::size_t l = 0; l < n; ++l) {
        if (counts[l] == 0) continue;
        s.impulses += counts[l];
        const auto count = static_cast<std::size_t>(counts[l]);
        if constexpr (kType == NoiseType::Anisotropic) {
            if (s.n + count + lanes > kFlushImpulses) Flush<kType>(s);
        } else {
            if (staged.n + count + lanes > StagedImpulses::kSize) {
                DrainStaged<kType, kBoundExponent>(s, staged);
            }
        }
        const VF ox = hn::Set(df, live.ox[l]), oy = hn::Set(df, live.oy[l]);
        dn::DrawCellImpulses<kType>(
            k, states[l], counts[l], [&](const dn::ImpulseBlock& b) GABOR_ALWAYS_INLINE {
                // As the scalar walk: d = (o - u) r.
                const VF ddx = dn::OffsetTimesR(ox, b.u32, r);
                const VF ddy = dn::OffsetTimesR(oy, b.v32, r);
                const VF u = Envelope(c, ddx, ddy);
                if constexpr (kType == NoiseType::Anisotropic) {
                    const VF t = hn::Add(u, hn::Set(df, c.exponent));
                    const dn::KeptLanes kept(
                        hn::And(b.valid, hn::And(hn::Lt(u, cutRelative), hn::Lt(t, cutAbsolute))));
                    const VF phase =
                        hn::MulAdd(hn::Set(df, c.phaseX), ddx, hn::Mul(hn::Set(df, c.phaseY), ddy));
                    kept.append(Windowed(c, b.weight, u), s.imp.weight() + s.n);
                    kept.append(t, s.imp.dx() + s.n);
                    kept.append(phase, s.imp.dy() + s.n);
                    s.n += kept.count();
                } else {
                    const dn::KeptLanes kept(hn::And(b.valid, hn::Lt(u, limit)));
                    kept.append(ddx, staged.dx + staged.n);
                    kept.append(ddy, staged.dy + staged.n);
                    kept.append(b.state, staged.state + staged.n);
                    staged.n += kept.count();
                }
            });
    }
    if constexpr (kType != NoiseType::Anisotropic) DrainStaged<kType, kBoundExponent>(s, staged);
}

// Cell offsets (di, dj) of a box `width` cells wide, row by row: the candidates of a support
// whose bounding box spans at most 9 x 9 cells are generated from it in lanes.
inline constexpr int kMaxBoxSide = 9;
struct BoxOffsets {
    HWY_ALIGN std::int32_t di[kMaxBoxSide * kMaxBoxSide + detail::kMaxLanes];
    HWY_ALIGN std::int32_t dj[kMaxBoxSide * kMaxBoxSide + detail::kMaxLanes];
};
constexpr BoxOffsets makeBoxOffsets(int width) {
    BoxOffsets b{};
    for (int l = 0; l < kMaxBoxSide * kMaxBoxSide; ++l) {
        b.di[l] = l % width;
        b.dj[l] = l / width;
    }
    return b;
}
inline constexpr BoxOffsets kBoxOffsets[kMaxBoxSide] = {
    makeBoxOffsets(1), makeBoxOffsets(2), makeBoxOffsets(3), makeBoxOffsets(4), makeBoxOffsets(5),
    makeBoxOffsets(6), makeBoxOffsets(7), makeBoxOffsets(8), makeBoxOffsets(9)};

// Two versions, so that the bound's constants do not take registers where it is not used.
template <NoiseType kType>
HWY_NOINLINE void DrawCells(PointState& s, LiveCells& live) {
    if (kType != NoiseType::Anisotropic && s.boundExponent) {
        DrawCellsT<kType, true>(s, live);
    } else {
        DrawCellsT<kType, false>(s, live);
    }
}

template <NoiseType kType>
HWY_INLINE float FilteredPointT(const detail::NoiseConstants& k, const FootprintFilter& fp,
                                glm::vec2 x, FilterStats* stats) {
    const DF df;
    const DI di;
    const std::size_t lanes = hn::Lanes(df);
    const Coefficients& c = fp.coefficients();
    detail::NeighbourhoodImpulses& imp = detail::threadNeighbourhood();
    imp.reserve(kFlushImpulses);
    // No kernel survives both cuts with u above min(cutRelative, cutAbsolute - the smallest
    // exponent any kernel can have), that exponent lowered by its float rounding.
    const double eMin = fp.minimumExponent();
    const double eSlack = 1e-5 * (eMin + fp.exponentScale());
    const double uLimit =
        std::min<double>(c.cutRelative, (c.cutAbsolute - (eMin - eSlack)) * (1.0 + 1e-6) + 1e-6);
    PointState s{k, c, imp, static_cast<float>(uLimit)};
    if constexpr (kType != NoiseType::Anisotropic) {
        // F^T (pi M) F for F = f (cos w, sin w) is f^2 (mean + amp cos(2 w - phi)).
        const float half = 0.5f * (c.mxx - c.myy);
        s.eMean = 0.5f * (c.mxx + c.myy);
        s.eAmp = std::sqrt(half * half + c.mxy * c.mxy);
        // The bound is worth its cost per impulse drawn only when it drops many of them (long
        // footprints, band-limited frequencies, at the larger footprints). Estimate the share
        // of the impulses within the pre-cut on u that the amplitude cut keeps, were the
        // exponents spread evenly over [eMin, eMax]: a kernel of exponent e is kept while
        // u < cutAbsolute - e, and u is about evenly spread over [0, uLimit] (area).
        const float fMax = kType == NoiseType::BandLimited ? k.freqLo + k.freqSpan : k.F0;
        const double eMax = fMax * fMax * (s.eMean + s.eAmp);
        if (c.cutAbsolute - eMax < uLimit) {  // else the amplitude cut drops nothing at all
            double keptShare = 0.0;
            constexpr int kSamples = 4;
            const double invLimit = 1.0 / uLimit;
            for (int i = 0; i < kSamples; ++i) {
                const double e = eMin + (eMax - eMin) * (i + 0.5) / kSamples;
                keptShare += std::clamp((c.cutAbsolute - e) * invLimit, 0.0, 1.0) / kSamples;
            }
            s.boundExponent = keptShare < 0.65;
        }
        if (s.boundExponent) {
            s.ePhi = std::atan2(c.mxy, half);
            // The exact exponent is formed from float F (|F| and its angle rounded) and float
            // M: within 1e-5 of the scale of its terms; the bound itself rounds far below that.
            s.eSlack = static_cast<float>(eSlack + 1e-5 * fp.exponentScale());
            s.cutLoose = c.cutAbsolute + 1e-5f * (1.0f + std::abs(c.cutAbsolute));
        }
    }

    // As the scalar walk (forEachSupportCell): x's cell and fraction, and the rows of cells
    // holding impulses within the support's bounding box.
    const float r = k.r;
    const glm::vec2 xc = x / r;
    const glm::vec2 base = glm::floor(xc);
    const glm::vec2 frac = xc - base;
    const glm::ivec2 cell(base);
    const double invR = 1.0 / r;
    const glm::dvec2 h = fp.supportHalfExtent() * invR;
    const int jLo = static_cast<int>(std::floor(frac.y - h.y));
    const int jHi = static_cast<int>(std::floor(frac.y + h.y));
    const int iLo = static_cast<int>(std::floor(frac.x - h.x));
    const int iHi = static_cast<int>(std::floor(frac.x + h.x));
    const VF fx = hn::Set(df, frac.x), fy = hn::Set(df, frac.y);
    LiveCells live;
    if (iHi - iLo < kMaxBoxSide && jHi - jLo < kMaxBoxSide) {
        // The whole box, culled by the ellipse in lanes.
        const int width = iHi - iLo + 1;
        const std::size_t n = static_cast<std::size_t>(width * (jHi - jLo + 1));
        const BoxOffsets& box = kBoxOffsets[width - 1];
        const auto i0 = hn::Set(di, iLo), j0 = hn::Set(di, jLo);
        const auto cx = hn::Set(di, cell.x), cy = hn::Set(di, cell.y);
        for (std::size_t i = 0; i < n; i += lanes) {
            const auto dI = hn::Add(i0, hn::Load(di, box.di + i));
            const auto dJ = hn::Add(j0, hn::Load(di, box.dj + i));
            CullCells(s, live, hn::Add(cx, dI), hn::Add(cy, dJ), hn::Sub(fx, hn::ConvertTo(df, dI)),
                      hn::Sub(fy, hn::ConvertTo(df, dJ)), hn::FirstN(df, n - i));
        }
    } else {
        // A wide support: row by row, each row's cells from the ellipse's extent over it,
        // packed across rows (a thin ellipse crosses many rows of a few cells each) and culled
        // a full vector at a time.
        constexpr std::size_t kPacked = 128;
        HWY_ALIGN std::int32_t packI[kPacked + detail::kMaxLanes];
        HWY_ALIGN std::int32_t packJ[kPacked + detail::kMaxLanes];
        std::size_t m = 0;
        const auto cx = hn::Set(di, cell.x), cy = hn::Set(di, cell.y);
        auto cullPacked = [&] {
            for (std::size_t i = 0; i < m; i += lanes) {
                const auto dI = hn::Load(di, packI + i), dJ = hn::Load(di, packJ + i);
                CullCells(s, live, hn::Add(cx, dI), hn::Add(cy, dJ),
                          hn::Sub(fx, hn::ConvertTo(df, dI)), hn::Sub(fy, hn::ConvertTo(df, dJ)),
                          hn::FirstN(df, m - i));
                if (live.n + lanes > LiveCells::kCells) DrawCells<kType>(s, live);
            }
            m = 0;
        };
        for (int dj = jLo; dj <= jHi; ++dj) {
            int rowLo, rowHi;
            if (!supportRowCells(fp, frac, dj, r, invR, rowLo, rowHi)) continue;
            const auto dJ = hn::Set(di, dj);
            for (int d = rowLo; d <= rowHi; d += static_cast<int>(lanes)) {
                hn::StoreU(hn::Iota(di, d), di, packI + m);
                hn::StoreU(dJ, di, packJ + m);
                m += std::min(lanes, static_cast<std::size_t>(rowHi - d + 1));
                if (m >= kPacked) cullPacked();
            }
        }
        cullPacked();
    }
    DrawCells<kType>(s, live);
    Flush<kType>(s);
    if (stats) {
        *stats =
            FilterStats{s.cells, s.impulses, s.kept, fp.mode(), FilterStats::Route::EllipseWalk};
    }
    return c.amplitude * s.sum;
}

// ---- The gather path, for round supports within a 9 x 9 box: the noise's own neighbourhood
// gatherer collects the impulses of the cells within the support's disc (the ellipse, for a
// round support), and the sum cuts them exactly, in one call as unfiltered evaluation does.
// Measured faster there than the path above, whose ellipse culling and pre-cuts pay only when
// the ellipse fills little of that disc.
namespace gathered {

// Per impulse, with d its offset and F its frequency vector: u = pi d^T Q d, t = u + pi F^T M F
// and phase = (2 pi Q A F) . d, in the same operation order as filteredCellSumScalar. F comes
// from the impulse's raw draws (angle, frequency), as the unfiltered sum makes it.
struct Terms {
    VF u, t, phase;  // phase in radians (anisotropic) or turns (VaryingTerms)
};

template <NoiseType kType>
HWY_INLINE Terms KernelTerms(const Coefficients& c, const VaryingCoefficients& v, VF dx, VF dy,
                             const float* HWY_RESTRICT angles, const float* HWY_RESTRICT freqs) {
    const DF df;
    Terms t;
    t.u = Envelope(c, dx, dy);
    if constexpr (kType == NoiseType::Anisotropic) {
        t.t = hn::Add(t.u, hn::Set(df, c.exponent));
        t.phase = hn::MulAdd(hn::Set(df, c.phaseX), dx, hn::Mul(hn::Set(df, c.phaseY), dy));
    } else {
        VaryingTerms<kType>(v, t.u, dx, dy, hn::Load(df, angles), hn::Load(df, freqs), t.t,
                            t.phase);
    }
    return t;
}

// The kernel's value from its terms: the anisotropic phase is in radians, the others' in turns.
template <NoiseType kType>
HWY_INLINE VF TermsValue(VF w, const Terms& t) {
    if constexpr (kType == NoiseType::Anisotropic) return KernelValue(w, t.t, t.phase);
    return KernelValueTurns(w, t.t, t.phase);
}

// Lanes inside both cuts. Padding lanes (beyond imp.count) have weight 0, so they add nothing
// even when kept; they are masked off only where kept lanes are counted.
HWY_INLINE MF InsideCuts(const Coefficients& c, const Terms& t) {
    const DF df;
    return hn::And(hn::Lt(t.u, hn::Set(df, c.cutRelative)),
                   hn::Lt(t.t, hn::Set(df, c.cutAbsolute)));
}

// Sum over the gathered impulses of w exp(-t) cos(phase), each lane masked by the cuts. Best
// when nearly every gathered impulse is kept (round, small footprints).
template <NoiseType kType, bool kCount, bool kAmplitudeCut = true>
HWY_INLINE float MaskedSum(const detail::NoiseConstants& k, const Coefficients& c,
                           detail::NeighbourhoodImpulses& imp, int* kept) {
    const DF df;
    const VaryingCoefficients v = MakeVaryingCoefficients<kType>(k, c);
    const std::size_t count = imp.count;
    std::size_t keptCount = 0;
    const float sum =
        dn::SumVectors(dn::PaddedToLanes(count), [&](std::size_t i) GABOR_ALWAYS_INLINE {
            const VF dx = hn::Load(df, imp.dx() + i), dy = hn::Load(df, imp.dy() + i);
            const Terms t = KernelTerms<kType>(c, v, dx, dy, imp.fx() + i, imp.fy() + i);
            MF keep = kAmplitudeCut ? InsideCuts(c, t) : hn::Lt(t.u, hn::Set(df, c.cutRelative));
            if constexpr (kCount) {
                keep = hn::And(hn::FirstN(df, i < count ? count - i : 0), keep);
                keptCount += hn::CountTrue(df, keep);
            }
            const VF w = Windowed(c, hn::Load(df, imp.weight() + i), t.u);
            return TermsValue<kType>(hn::IfThenElseZero(keep, w), t);
        });
    if constexpr (kCount) *kept = static_cast<int>(keptCount);
    return sum;
}

// The same sum in two passes: the cuts first, compacting (w, t, phase) of the kept impulses in
// place (into the weight, dx and dy arrays; a store at n <= i only overwrites lanes already
// read), then exp and cos over the kept ones only. Best when the cuts drop many (kernels cut
// by K').
template <NoiseType kType>
HWY_INLINE float CompactedSum(const detail::NoiseConstants& k, const Coefficients& c,
                              detail::NeighbourhoodImpulses& imp, int* kept) {
    const DF df;
    const VaryingCoefficients v = MakeVaryingCoefficients<kType>(k, c);
    const std::size_t lanes = hn::Lanes(df);
    const std::size_t count = imp.count;
    float* HWY_RESTRICT w = imp.weight();
    float* HWY_RESTRICT t = imp.dx();
    float* HWY_RESTRICT phase = imp.dy();
    std::size_t n = 0;
    for (std::size_t i = 0; i < dn::PaddedToLanes(count); i += lanes) {
        const VF dx = hn::Load(df, imp.dx() + i), dy = hn::Load(df, imp.dy() + i);
        const Terms terms = KernelTerms<kType>(c, v, dx, dy, imp.fx() + i, imp.fy() + i);
        const VF weight = Windowed(c, hn::Load(df, w + i), terms.u);
        const dn::KeptLanes inside(
            hn::And(hn::FirstN(df, i < count ? count - i : 0), InsideCuts(c, terms)));
        inside.append(weight, w + n);
        inside.append(terms.t, t + n);
        inside.append(terms.phase, phase + n);
        n += inside.count();
    }
    if (kept) *kept = static_cast<int>(n);
    return SumKept<kType != NoiseType::Anisotropic>(w, t, phase, n);
}

// Band-limited kernels that the amplitude cut will drop whatever their angle, dropped while
// gathered: u + pi F^T M F >= |d|^2 lambda_min(pi Q) + |F|^2 lambda_min(pi M), both lowered
// by a bound on their float rounding. At larger footprints only the lowest frequencies
// survive, and this spares the others their sine and cosine (and a place in the buffers).
struct BandPreCut {
    float qLow;      // lambda_min(pi Q) (1 - 1e-5)
    float mLow;      // lambda_min(pi M)
    float slack;     // the exponent's float rounding
    float cutLoose;  // cutAbsolute, loosened by the rounding of u + the bound
    HWY_INLINE MF operator()(VF d2, const dn::ImpulseBlock& b) const {
        const DF df;
        const VF low = hn::MulAdd(hn::Mul(b.freq, b.freq), hn::Set(df, mLow),
                                  hn::MulSub(d2, hn::Set(df, qLow), hn::Set(df, slack)));
        return hn::Lt(low, hn::Set(df, cutLoose));
    }
};

HWY_INLINE BandPreCut MakeBandPreCut(const FootprintFilter& fp) {
    const float cutAbsolute = fp.coefficients().cutAbsolute;
    return BandPreCut{static_cast<float>(fp.envelopeFloor() * (1.0 - 1e-5)),
                      static_cast<float>(fp.exponentFloor()),
                      static_cast<float>(2e-5 * fp.exponentScale() + 1e-6),
                      cutAbsolute + 1e-5f * (1.0f + std::abs(cutAbsolute))};
}

template <NoiseType kType>
HWY_INLINE float PointT(const detail::NoiseConstants& k, const FootprintFilter& fp, glm::vec2 x,
                        float cull2, int extent, bool compact, detail::NeighbourhoodImpulses& imp,
                        int* kept) {
    const Coefficients& c = fp.coefficients();
    if constexpr (kType == NoiseType::BandLimited) {
        if (compact) {
            dn::GatherRaw<kType>(k, x, cull2, extent, imp, MakeBandPreCut(fp));
            return CompactedSum<kType>(k, c, imp, kept);
        }
    }
    // Extent 1 (every small footprint) as its own copy, its loops of known length as in
    // unfiltered evaluation.
    if (extent == 1) {
        dn::GatherRaw<kType>(k, x, cull2, 1, imp);
    } else {
        dn::GatherRaw<kType>(k, x, cull2, extent, imp);
    }
    if (compact) return CompactedSum<kType>(k, c, imp, kept);
    // The amplitude cut drops nothing that the envelope's cut keeps when even the largest
    // exponent over every F (pi M's largest eigenvalue times the largest |F|^2), rounded up,
    // stays below it: every small footprint.
    double eMax = c.exponent;
    if constexpr (kType != NoiseType::Anisotropic) {
        const double half = 0.5 * (c.mxx - c.myy);
        const double fMax = kType == NoiseType::BandLimited ? k.freqLo + k.freqSpan : k.F0;
        eMax = fMax * fMax * (0.5 * (c.mxx + c.myy) + std::sqrt(half * half + c.mxy * c.mxy));
    }
    if ((c.cutRelative + eMax) * (1.0 + 1e-4) < c.cutAbsolute) {
        return kept ? MaskedSum<kType, true, false>(k, c, imp, kept)
                    : MaskedSum<kType, false, false>(k, c, imp, kept);
    }
    return kept ? MaskedSum<kType, true>(k, c, imp, kept)
                : MaskedSum<kType, false>(k, c, imp, kept);
}

}  // namespace gathered

// The impulses of the (2 extent + 1)^2 cells around x within sqrt(cull2) of it, gathered and
// summed with their filtered kernels. Both sums are exact; `compact` only chooses the faster.
// Stores the number of kernels kept in *kept and of impulses gathered in *gatheredCount unless
// kept is null.
float GatheredPoint(const detail::NoiseConstants& k, const FootprintFilter& fp, glm::vec2 x,
                    float cull2, int extent, bool compact, int* kept, int* gatheredCount) {
    detail::NeighbourhoodImpulses& imp = detail::threadNeighbourhood();
    float sum = 0.0f;
    switch (k.type) {
        case NoiseType::Anisotropic:
            sum = gathered::PointT<NoiseType::Anisotropic>(k, fp, x, cull2, extent, compact, imp,
                                                           kept);
            break;
        case NoiseType::Isotropic:
            sum =
                gathered::PointT<NoiseType::Isotropic>(k, fp, x, cull2, extent, compact, imp, kept);
            break;
        case NoiseType::BandLimited:
            sum = gathered::PointT<NoiseType::BandLimited>(k, fp, x, cull2, extent, compact, imp,
                                                           kept);
            break;
    }
    if (kept) *gatheredCount = static_cast<int>(imp.count);
    return sum;
}

float FilteredPoint(const detail::NoiseConstants& k, const FootprintFilter& fp, glm::vec2 x,
                    FilterStats* stats) {
    switch (k.type) {
        case NoiseType::Anisotropic:
            return FilteredPointT<NoiseType::Anisotropic>(k, fp, x, stats);
        case NoiseType::Isotropic:
            return FilteredPointT<NoiseType::Isotropic>(k, fp, x, stats);
        case NoiseType::BandLimited:
            return FilteredPointT<NoiseType::BandLimited>(k, fp, x, stats);
    }
    return 0.0f;
}

}  // namespace gabor::filtered::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace gabor {
namespace filtered {

HWY_EXPORT(FilteredPoint);
HWY_EXPORT(GatheredPoint);

// The gatherer's widest neighbourhood: 9 x 9 cells.
constexpr int kMaxGatherExtent = 4;

}  // namespace filtered

float evaluateFiltered(const GaborNoise& noise, glm::vec2 x, const FootprintFilter& fp,
                       FilterStats* stats) {
    if (fp.mode() != FootprintFilter::Mode::Filtered || !usablePoint(x, noise.radius())) {
        return evaluateFilteredScalar(noise, x, fp, stats);
    }
    // The route, decided from squares: no square root or division on this per-point path.
    const double r = noise.radius();
    const glm::dvec2 h2 = fp.supportHalfExtent2();
    const double reach2 = std::max(h2.x, h2.y);
    // Cells -e..e around x's cell cover x +- h whenever e >= h / r.
    int extent = 1;
    while (extent <= filtered::kMaxGatherExtent && reach2 > extent * extent * r * r)
        ++extent;
    if (extent > filtered::kMaxGatherExtent || fp.supportThinnerThan(0.5)) {
        return HWY_DYNAMIC_DISPATCH(filtered::FilteredPoint)(detail::noiseConstants(noise), fp, x,
                                                             stats);
    }
    // A small footprint's support reaches just past r, but the 3 x 3 cells reach from x to at
    // least r + the distance to its cell's nearest side: usually enough, and then far cheaper.
    if (extent == 2) {
        const float rf = noise.radius();
        const glm::vec2 xc = x / rf;
        const glm::vec2 frac = xc - glm::floor(xc);
        const double reach =
            r * (1.0f + std::min(std::min(frac.x, 1.0f - frac.x), std::min(frac.y, 1.0f - frac.y)));
        if (h2.x <= reach * reach && h2.y <= reach * reach) extent = 1;
    }
    // The gatherer keeps the impulses within the disc holding the support ellipse (the margin
    // covers float rounding of the cuts); the sum's exact cuts keep those within the ellipse.
    const auto cull2 = static_cast<float>(fp.supportRadius2() * (1.0 + 1e-4));
    // When the amplitude cut is likely to drop kernels (K'max below 0.2 K, log -1.6),
    // compacting first saves exp and cos on dropped lanes; otherwise one masked pass is cheaper.
    const bool compact = fp.logMaxAmplitudeRatio() < -1.6;
    int kept = 0, gathered = 0;
    const float sum = HWY_DYNAMIC_DISPATCH(filtered::GatheredPoint)(
        detail::noiseConstants(noise), fp, x, cull2, extent, compact, stats ? &kept : nullptr,
        &gathered);
    if (stats) {
        const int side = 2 * extent + 1;
        *stats =
            FilterStats{side * side, gathered, kept, fp.mode(), FilterStats::Route::DiscGather};
    }
    return fp.coefficients().amplitude * sum;
}

}  // namespace gabor

#endif  // HWY_ONCE
