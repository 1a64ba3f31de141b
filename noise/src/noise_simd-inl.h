// Per-target SIMD code of the Gabor noise fast paths: cell seeds, Poisson counts and impulses
// drawn in vector lanes (LCG jump-ahead), neighbourhood gathering, and the kernel sums of
// evaluate() and evaluateRow(). Included once per Highway target through foreach_target.h.
//
// Every quantity the scalar reference computes and then compares (u, v, weight, offsets,
// squared distances against r^2, Poisson products against exp(-mean)) comes out here with the
// same float/double value: the same operations in the same order, fused multiply-adds only
// where the product is exact, and no implicit contraction (the including file must turn it
// off, as noise_fast.cpp does). So the fast paths keep and drop exactly the impulses
// evaluateScalar keeps and drops; only the transcendental functions and the order of the
// final sum differ, by float rounding.

// Per-target include guard (the Highway idiom: the toggle flips once per target).
#if defined(GABOR_NOISE_SIMD_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef GABOR_NOISE_SIMD_INL_H_
#undef GABOR_NOISE_SIMD_INL_H_
#else
#define GABOR_NOISE_SIMD_INL_H_
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <type_traits>

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "neighbourhood.h"
#include "noise_simd.h"

// Lambdas in the hot loops must inline like the HWY_INLINE functions around them.
#ifndef GABOR_ALWAYS_INLINE
#define GABOR_ALWAYS_INLINE __attribute__((always_inline))
#endif

HWY_BEFORE_NAMESPACE();
namespace gabor::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::CappedTag<float, kMaxLanes>;
using DU = hn::RebindToUnsigned<DF>;
using DI = hn::RebindToSigned<DF>;
using DD = hn::CappedTag<double, kMaxLanes / 2>;
using DDU = hn::Rebind<std::uint32_t, DD>;
using DDI = hn::Rebind<std::int32_t, DD>;
using VF = hn::Vec<DF>;
using VU = hn::Vec<DU>;
using MF = hn::Mask<DF>;

inline constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;
// Largest number of cells gathered around one point: extent 4, i.e. 9 x 9 cells.
inline constexpr int kMaxExtent = 4;
inline constexpr std::size_t kMaxCells = (2 * kMaxExtent + 1) * (2 * kMaxExtent + 1);

// ------------------------------------------------------------------ seeds

template <class D>
HWY_INLINE hn::Vec<D> MixBitsV(D d, hn::Vec<D> h) {
    h = hn::Xor(h, hn::ShiftRight<16>(h));
    h = hn::Mul(h, hn::Set(d, 0x85ebca6bu));
    h = hn::Xor(h, hn::ShiftRight<13>(h));
    h = hn::Mul(h, hn::Set(d, 0xc2b2ae35u));
    return hn::Xor(h, hn::ShiftRight<16>(h));
}

template <class D>
HWY_INLINE hn::Vec<D> SpreadBitsV(D d, hn::Vec<D> v) {
    v = hn::And(v, hn::Set(d, 0xffffu));
    v = hn::And(hn::Or(v, hn::ShiftLeft<8>(v)), hn::Set(d, 0x00ff00ffu));
    v = hn::And(hn::Or(v, hn::ShiftLeft<4>(v)), hn::Set(d, 0x0f0f0f0fu));
    v = hn::And(hn::Or(v, hn::ShiftLeft<2>(v)), hn::Set(d, 0x33333333u));
    return hn::And(hn::Or(v, hn::ShiftLeft<1>(v)), hn::Set(d, 0x55555555u));
}

// cellSeed2D (gabor/random.h) of cells (x, y) in lanes.
HWY_INLINE VU CellSeedsV(const NoiseConstants& k, VU x, VU y) {
    const DU du;
    const VU offset = hn::Set(du, k.seed);
    VU s;
    if (k.seeding == Seeding::Paper) {
        s = hn::Add(hn::Or(SpreadBitsV(du, x), hn::ShiftLeft<1>(SpreadBitsV(du, y))), offset);
    } else {
        const VU h = MixBitsV(
            du, hn::Xor(hn::Mul(x, hn::Set(du, 0x9e3779b1u)), MixBitsV(du, hn::Add(y, offset))));
        s = MixBitsV(du, hn::Add(h, offset));
    }
    return hn::IfThenElse(hn::Eq(s, hn::Zero(du)), hn::Set(du, 1u), s);
}

// seeds[i] = cellSeed2D(ix[i], iy[i]) for i < n, and 0 (an empty stream, see PoissonCounts)
// up to the next multiple of kMaxLanes. ix and iy must be readable that far.
HWY_INLINE void CellSeeds(const NoiseConstants& k, const std::int32_t* HWY_RESTRICT ix,
                          const std::int32_t* HWY_RESTRICT iy, std::size_t n,
                          std::uint32_t* HWY_RESTRICT seeds) {
    const DU du;
    const std::size_t lanes = hn::Lanes(du);
    for (std::size_t i = 0; i < (n + kMaxLanes - 1) / kMaxLanes * kMaxLanes; i += lanes) {
        const VU x = hn::LoadU(du, reinterpret_cast<const std::uint32_t*>(ix + i));
        const VU y = hn::LoadU(du, reinterpret_cast<const std::uint32_t*>(iy + i));
        const auto valid = hn::FirstN(du, i < n ? n - i : 0);
        hn::StoreU(hn::IfThenElseZero(valid, CellSeedsV(k, x, y)), du, seeds + i);
    }
}

// ------------------------------------------------------------------ Poisson counts

// Lcg::uniformDouble of LCG states in lanes: double(s) * 2^-32, exactly.
HWY_INLINE hn::Vec<DD> UnitDouble(hn::Vec<DDU> s) {
    const DD dd;
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
    // AVX-512 converts unsigned integers directly (Highway 1.0 has no u32 -> f64 promotion).
    const hn::Vec<DD> value{_mm512_cvtepu32_pd(s.raw)};
    return hn::Mul(value, hn::Set(dd, 0x1p-32));
#else
    // s - 2^31 converts exactly as a signed integer; y 2^-32 + 1/2 has at most 32 significant
    // bits, so the fused multiply-add is exact too.
    const DDI di;
    const auto centred = hn::BitCast(di, hn::Xor(s, hn::Set(DDU(), 0x80000000u)));
    return hn::MulAdd(hn::PromoteTo(dd, centred), hn::Set(dd, 0x1p-32), hn::Set(dd, 0.5));
#endif
}

// Knuth's Poisson draw (Lcg::poisson) in every lane: `while (t > e && k < cap) { ++k;
// t *= uniform(); }`, with the products multiplied in the scalar loop's order so that the
// counts are identical. As t only decreases, the count is the number of products t_1, t_2, ...
// (up to cap) above e, so each step subtracts its comparison's mask from the count, with no
// blend; lanes that have finished keep multiplying by values in [0, 1) and stay <= e. Draws a
// group of 1 to 4 vectors of cells (the more vectors in one loop, the fewer loops run to the
// longest stream of a group, and the more independent products per step); stores the counts.
template <int kVectors>
HWY_INLINE void PoissonGroup(const NoiseConstants& k, const std::uint32_t* HWY_RESTRICT seeds,
                             std::int64_t* HWY_RESTRICT countLanes) {
    static_assert(kVectors >= 1 && kVectors <= 4);
    const DD dd;
    const DDU du;
    const hn::RebindToSigned<DD> di;
    const std::size_t lanes = hn::Lanes(dd);
    const auto threshold = hn::Set(dd, k.expMinusMean);
    // One stream per vector: seed, running product t and count (a negated sum of masks).
    struct Streams {
        hn::Vec<DDU> seed;
        hn::Vec<DD> t;
        hn::Vec<decltype(di)> count;
    };
    std::uint32_t power = kLcgMultiplier;  // a^j for draw j
    auto start = [&](int v) GABOR_ALWAYS_INLINE {
        const auto seed = v < kVectors ? hn::LoadU(du, seeds + v * lanes) : hn::Zero(du);
        return Streams{seed, UnitDouble(hn::Mul(seed, hn::Set(du, power))), hn::Zero(di)};
    };
    Streams s0 = start(0), s1 = start(1), s2 = start(2), s3 = start(3);
    // Whether the last step counted a product above e in some lane (so a later one may be).
    auto any = hn::MaskFromVec(hn::Set(dd, -1.0));
    // Counts the product of this step, then multiplies in the next draw.
    auto step = [&]() GABOR_ALWAYS_INLINE {
        power *= kLcgMultiplier;
        const auto next = hn::Set(du, power);
        auto advance = [&](Streams& st) GABOR_ALWAYS_INLINE {
            const auto above = hn::Gt(st.t, threshold);
            st.count = hn::Sub(st.count, hn::BitCast(di, hn::VecFromMask(dd, above)));
            st.t = hn::Mul(st.t, UnitDouble(hn::Mul(st.seed, next)));
            return above;
        };
        any = advance(s0);
        if constexpr (kVectors > 1) any = hn::Or(any, advance(s1));
        if constexpr (kVectors > 2) any = hn::Or(any, advance(s2));
        if constexpr (kVectors > 3) any = hn::Or(any, advance(s3));
    };
    int steps = 0;  // products counted
    while (!hn::AllFalse(dd, any)) {
        if (steps + 2 <= k.cap) {
            step();
            step();
            steps += 2;
        } else {
            for (; steps < k.cap; ++steps)
                step();
            break;
        }
    }
    hn::Store(s0.count, di, countLanes);
    if constexpr (kVectors > 1) hn::Store(s1.count, di, countLanes + lanes);
    if constexpr (kVectors > 2) hn::Store(s2.count, di, countLanes + 2 * lanes);
    if constexpr (kVectors > 3) hn::Store(s3.count, di, countLanes + 3 * lanes);
}

// Poisson counts of n cells, a cell per double lane: counts[i], and the LCG state after the
// draw, seeds[i] * a^(counts[i] + 1). seeds must hold 0 from n to the next multiple of
// kMaxLanes: that stream is all zeros and ends at once.
HWY_INLINE void PoissonCounts(const NoiseConstants& k, const std::uint32_t* HWY_RESTRICT seeds,
                              std::size_t n, std::int32_t* HWY_RESTRICT counts,
                              std::uint32_t* HWY_RESTRICT states) {
    const std::size_t lanes = hn::Lanes(DD());
    HWY_ALIGN std::int64_t countLanes[4 * kMaxLanes];
    for (std::size_t c0 = 0; c0 < n; c0 += 4 * lanes) {
        switch ((n - c0 + lanes - 1) / lanes) {
            case 1:
                PoissonGroup<1>(k, seeds + c0, countLanes);
                break;
            case 2:
                PoissonGroup<2>(k, seeds + c0, countLanes);
                break;
            case 3:
                PoissonGroup<3>(k, seeds + c0, countLanes);
                break;
            default:
                PoissonGroup<4>(k, seeds + c0, countLanes);
                break;
        }
        const std::size_t end = std::min(n - c0, 4 * lanes);
        for (std::size_t i = 0; i < end; ++i) {
            const auto count = static_cast<std::int32_t>(countLanes[i]);
            counts[c0 + i] = count;
            states[c0 + i] = seeds[c0 + i] * lcgPowerFast(static_cast<std::size_t>(count) + 1);
        }
    }
}

// ------------------------------------------------------------------ impulses

constexpr int drawsPerImpulse(NoiseType type) {
    return type == NoiseType::Anisotropic ? 3 : type == NoiseType::Isotropic ? 4 : 5;
}

// The draws of a block of up to Lanes impulses of one cell. The positions are kept as the
// integers float(state) = u 2^32; OffsetTimesR turns them into offsets. freq is drawn only by
// band-limited noise and angle only by isotropic and band-limited noise (else zero).
struct PlaneBlock {
    VU state;     // each lane's stream state at its u draw (its later draws: times A^c)
    VF u32, v32;  // u 2^32, v 2^32 (exact integers in float)
    MF valid;     // lanes that are impulses of the cell
};

struct ImpulseBlock : PlaneBlock {
    VF weight, freq, angle;
};

// (origin - u) r as evaluateScalar computes it, from u 2^32: the product by -2^-32 is exact,
// so the fused multiply-add rounds exactly as origin - u does.
HWY_INLINE VF OffsetTimesR(VF origin, VF u32, VF r) {
    return hn::Mul(hn::MulAdd(u32, hn::Set(DF(), -0x1p-32f), origin), r);
}

// The draws after u and v of impulses whose streams are at `state` at their u draw, as
// GaborNoise::cellImpulses makes them: the weight and (isotropic, band-limited) the angle and
// (band-limited) the frequency; the draw `after` places past u is state a^after.
struct LaterDraws {
    VF weight, freq, angle;
};

template <NoiseType kType>
HWY_INLINE LaterDraws DrawsAfterU(const NoiseConstants& k, VU state) {
    const DF df;
    const DU du;
    auto draw = [&](int after) GABOR_ALWAYS_INLINE {
        return hn::ConvertTo(df, hn::Mul(state, hn::Set(du, lcgPower(after))));
    };
    const VF scale = hn::Set(df, 0x1p-32f);
    LaterDraws d;
    // uniform(lo, hi) = lo + (hi - lo) u, as Lcg::uniform; for (-1, 1) the product 2 u is
    // exact, so one fused multiply-add rounds as the scalar sum does.
    d.weight = hn::MulAdd(draw(2), hn::Set(df, 0x1p-31f), hn::Set(df, -1.0f));
    d.freq = hn::Zero(df);
    d.angle = hn::Zero(df);
    if constexpr (kType == NoiseType::Isotropic) {
        d.angle = hn::Add(hn::Set(df, k.angleLo),
                          hn::Mul(hn::Set(df, k.angleSpan), hn::Mul(draw(3), scale)));
    } else if constexpr (kType == NoiseType::BandLimited) {
        d.freq = hn::Add(hn::Set(df, k.freqLo),
                         hn::Mul(hn::Set(df, k.freqSpan), hn::Mul(draw(3), scale)));
        d.angle = hn::Add(hn::Set(df, k.angleLo),
                          hn::Mul(hn::Set(df, k.angleSpan), hn::Mul(draw(4), scale)));
    }
    return d;
}

// Runs block(base, valid) over the impulses of a cell whose stream is at `state` after its
// Poisson draw and that holds `count` impulses, Lanes impulses at a time: base is the stream's
// state before the block's first impulse, valid its lanes that are impulses. `jump` is a
// JumpTable (2D) or JumpTable3D for the cell's draws per impulse.
template <class Table, class Block>
HWY_INLINE void ForEachImpulseBlock(const Table& jump, std::uint32_t state, int count,
                                    Block&& block) {
    const DF df;
    const DU du;
    const std::size_t lanes = hn::Lanes(df);
    const std::uint32_t stride = jump.stride[lanes];
    for (int i0 = 0; i0 < count; i0 += static_cast<int>(lanes)) {
        block(hn::Set(du, state), hn::FirstN(df, static_cast<std::size_t>(count - i0)));
        state *= stride;
    }
}

// The stream state at draw `component` of each lane's impulse of a block.
template <class Table>
HWY_INLINE VU DrawState(const Table& jump, VU base, int component) {
    return hn::Mul(base, hn::Load(DU(), jump.lane[component]));
}

// The first two draws (u, v) of a block's impulses, shared by the 2D and 3D lattices.
template <class Table>
HWY_INLINE void DrawPlane(const Table& jump, VU base, MF valid, PlaneBlock& b) {
    const DF df;
    b.valid = valid;
    b.state = DrawState(jump, base, 0);
    b.u32 = hn::ConvertTo(df, b.state);
    b.v32 = hn::ConvertTo(df, DrawState(jump, base, 1));
}

// Draws the impulses of a cell, a block of Lanes impulses at a time (see ForEachImpulseBlock),
// and hands each block to sink(block). The draws are those of GaborNoise::cellImpulses, in the
// same stream order. (A sink that reads only the positions and the state leaves the other draws
// to be optimised away.)
template <NoiseType kType, class Sink>
HWY_INLINE void DrawCellImpulses(const NoiseConstants& k, std::uint32_t state, int count,
                                 Sink&& sink) {
    const JumpTable& jump = kJumpTables[drawsPerImpulse(kType) - 3];
    ForEachImpulseBlock(jump, state, count, [&](VU base, MF valid) GABOR_ALWAYS_INLINE {
        ImpulseBlock b;
        DrawPlane(jump, base, valid, b);
        const LaterDraws later = DrawsAfterU<kType>(k, b.state);
        b.weight = later.weight;
        b.freq = later.freq;
        b.angle = later.angle;
        sink(b);
    });
}

// The lane permutation of an 8-lane vector (see KeptLanes).
template <class D>
struct LanePermutation {
    hn::Vec<hn::RebindToSigned<D>> lanes;
};

// The byte shuffle of a 4-lane vector (see KeptLanes).
template <class D>
struct ByteShuffle {
    hn::Vec<hn::Repartition<std::uint8_t, D>> bytes;
};

// The lanes a mask keeps (an impulse block's cut, a cell culling), packed to the front of
// vectors in lane order for appending to structure-of-arrays buffers; the lanes past count()
// are unspecified, so a buffer needs a vector of slack past its end. The permutation is worked
// out once per mask and applied to every array the mask packs. Highway's Compress is used only
// on targets with an instruction for it (AVX-512) and on one lane: on AVX2 and SSE4, Highway
// 1.0.3 reads its permutation from a function-local constexpr table that GCC 12 copies onto the
// stack at every call (1 KiB on AVX2, a `rep movsq`), measured with perf as three quarters of
// evaluate()'s time on AVX2. The table here is a namespace-scope constant (noise_simd.h).
// (A template, so that the branches of other lane counts are not instantiated.)
template <class D>
class KeptLanesOf {
public:
    static constexpr std::size_t kLanes = hn::MaxLanes(D());

    explicit KeptLanesOf(hn::Mask<D> keep) {
        if constexpr (kLanes == 8 || kLanes == 4) {
            std::uint8_t bits[1];  // StoreMaskBits writes whole bytes: one for up to 8 lanes
            hn::StoreMaskBits(D(), keep, bits);
            count_ = hwy::PopCount(bits[0]);
            if constexpr (kLanes == 8) {
                shuffle_.lanes = hn::Load(hn::RebindToSigned<D>(), kKeptLanes8.index[bits[0]]);
            } else {
                const hn::Repartition<std::uint8_t, D> db;
                shuffle_.bytes = hn::Load(db, kKeptBytes4.index[bits[0]]);
            }
        } else {
            shuffle_ = keep;
            count_ = hn::CountTrue(D(), keep);
        }
    }

    std::size_t count() const { return count_; }

    // Stores v's kept lanes (float, int32 or uint32) at dst, and unspecified values up to a
    // vector's width past them.
    template <class V, typename T>
    HWY_INLINE void append(V v, T* HWY_RESTRICT dst) const {
        const hn::DFromV<V> d;
        if constexpr (kLanes == 8) {
            // One lane-crossing permutation (vpermps): on Zen 3 6% to 10% faster per evaluation
            // than a byte shuffle of each 128-bit half, which the Zen 1 rounds preferred.
            const hn::RebindToSigned<decltype(d)> di;
            hn::StoreU(
                hn::TableLookupLanes(v, hn::IndicesFromVec(d, hn::BitCast(di, shuffle_.lanes))), d,
                dst);
        } else if constexpr (kLanes == 4) {
            const hn::Repartition<std::uint8_t, decltype(d)> db;
            hn::StoreU(hn::BitCast(d, hn::TableLookupBytes(hn::BitCast(db, v), shuffle_.bytes)), d,
                       dst);
        } else {
            hn::StoreU(hn::Compress(v, hn::RebindMask(d, shuffle_)), d, dst);
        }
    }

private:
    std::size_t count_ = 0;
    // 8 lanes: a lane permutation; 4 lanes: a byte shuffle; else the mask itself.
    std::conditional_t<kLanes == 8, LanePermutation<D>,
                       std::conditional_t<kLanes == 4, ByteShuffle<D>, hn::Mask<D>>>
        shuffle_;
};

using KeptLanes = KeptLanesOf<DF>;

// 1.5 2^23: adding it to a float of magnitude below 2^22 rounds that float to an integer, which
// the sum's low mantissa bits then hold (its representation is kShifterBits plus the integer).
inline constexpr float kShifter = 12582912.0f;
inline constexpr std::int32_t kShifterBits = 0x4b400000;

// Polynomials by Estrin's scheme (shorter dependency chains, two more operations) on targets of
// at most 4 lanes, Horner's on wider ones. A point's few vectors of kernels do not fill the
// out-of-order window, so with narrow vectors the kernel sums wait on the polynomials' chains
// (SSE4 and the one-lane target measured +3 to 5% with Estrin); with 8 lanes on a CPU that
// splits 256-bit operations (Zen 1) the extra operations cost more (AVX2 -2 to 7%).
inline constexpr bool kShortChains = hn::MaxLanes(DF()) < 8;

// round(x) to nearest even for |x| < 2^22, branch-free on every target (Highway's Round on the
// one-lane fallback branches on the sign, which is random for a kernel's phase).
HWY_INLINE VF RoundSmall(VF x) {
    const VF shifter = hn::Set(DF(), kShifter);
    return hn::Sub(hn::Add(x, shifter), shifter);
}

// sin x and cos x sharing one range reduction: x = q pi/2 + t with |t| <= pi/4 (pi/2 split in
// three parts, the first two short enough that q times them is exact for |x| < 1e4), then
// minimax polynomials on [-pi/4, pi/4] (the classic single-precision ones) and the quadrant's
// swap and signs. Measured against double sin/cos: within 1.6 ulp for |x| < 2 pi, and an
// absolute error below 1e-7 for |x| < 1e4.
HWY_INLINE void SinCos(VF x, VF& sine, VF& cosine) {
    const DF df;
    const DI di;
    // q = round(x 2 / pi) by the 1.5 2^23 shifter (see ExpNonPositive): q's low bits are then
    // the low bits of the sum's representation, which is all the quadrant logic reads.
    const VF shifted = hn::MulAdd(x, hn::Set(df, 0.636619772367581343f), hn::Set(df, kShifter));
    const VF q = hn::Sub(shifted, hn::Set(df, kShifter));
    VF t = hn::MulAdd(q, hn::Set(df, -1.5703125f), x);
    t = hn::MulAdd(q, hn::Set(df, -4.837512969970703125e-4f), t);
    t = hn::MulAdd(q, hn::Set(df, -7.549789948768648e-8f), t);
    const VF z = hn::Mul(t, t);
    VF sp = hn::MulAdd(z, hn::Set(df, -1.9515295891e-4f), hn::Set(df, 8.3321608736e-3f));
    sp = hn::MulAdd(z, sp, hn::Set(df, -1.6666654611e-1f));
    const VF sinT = hn::MulAdd(hn::Mul(t, z), sp, t);
    VF cp = hn::MulAdd(z, hn::Set(df, 2.443315711809948e-5f), hn::Set(df, -1.388731625493765e-3f));
    cp = hn::MulAdd(z, cp, hn::Set(df, 4.166664568298827e-2f));
    const VF cosT =
        hn::MulAdd(hn::Mul(z, z), cp, hn::MulAdd(z, hn::Set(df, -0.5f), hn::Set(df, 1.0f)));
    const auto qi = hn::BitCast(di, shifted);
    const auto odd = hn::RebindMask(df, hn::Ne(hn::And(qi, hn::Set(di, 1)), hn::Zero(di)));
    const auto signMask = hn::Set(di, static_cast<std::int32_t>(0x80000000u));
    const VF sinSign = hn::BitCast(df, hn::And(hn::ShiftLeft<30>(qi), signMask));
    const VF cosSign =
        hn::BitCast(df, hn::And(hn::ShiftLeft<30>(hn::Add(qi, hn::Set(di, 1))), signMask));
    sine = hn::Xor(hn::IfThenElse(odd, cosT, sinT), sinSign);
    cosine = hn::Xor(hn::IfThenElse(odd, sinT, cosT), cosSign);
}

// e^x for x <= 0, the kernels' envelopes (unfiltered -pi a^2 |d|^2 > -3, filtered exponents
// down to -80), x clamped at -87 (where e^x is still a normal float): x = n ln 2 + f with
// |f| <= ln 2 / 2 (ln 2 split in two, the first part short enough that n times it is exact), the
// Taylor polynomial of degree 7 in f (truncation below 6e-9 relative), and 2^n as an exponent
// field. About half the operations of Highway's Exp, which covers the whole float range.
HWY_INLINE VF ExpNonPositive(VF x) {
    const DF df;
    const DI di;
    x = hn::Max(x, hn::Set(df, -87.0f));
    // n = round(x / ln 2) by adding 1.5 2^23, where the float spacing is 1: the sum's low
    // mantissa bits are then n itself, so 2^n needs no float-to-int conversion (Highway's
    // ConvertTo adds an overflow fix-up of four instructions on x86, for a range n never leaves).
    const VF shifted = hn::MulAdd(x, hn::Set(df, 1.44269504088896341f), hn::Set(df, kShifter));
    const VF n = hn::Sub(shifted, hn::Set(df, kShifter));
    VF f = hn::MulAdd(n, hn::Set(df, -0.693145751953125f), x);
    f = hn::MulAdd(n, hn::Set(df, -1.428606820309417e-6f), f);
    VF p;
    if constexpr (kShortChains) {
        // Estrin's scheme (pairs, then f^2 and f^4): a chain of 4 operations instead of 7.
        const VF f2 = hn::Mul(f, f);
        const VF f4 = hn::Mul(f2, f2);
        const VF c01 = hn::MulAdd(f, hn::Set(df, 1.0f), hn::Set(df, 1.0f));
        const VF c23 = hn::MulAdd(f, hn::Set(df, 1.0f / 6.0f), hn::Set(df, 0.5f));
        const VF c45 = hn::MulAdd(f, hn::Set(df, 1.0f / 120.0f), hn::Set(df, 1.0f / 24.0f));
        const VF c67 = hn::MulAdd(f, hn::Set(df, 1.0f / 5040.0f), hn::Set(df, 1.0f / 720.0f));
        p = hn::MulAdd(f4, hn::MulAdd(f2, c67, c45), hn::MulAdd(f2, c23, c01));
    } else {
        p = hn::MulAdd(hn::Set(df, 1.0f / 5040.0f), f, hn::Set(df, 1.0f / 720.0f));
        p = hn::MulAdd(p, f, hn::Set(df, 1.0f / 120.0f));
        p = hn::MulAdd(p, f, hn::Set(df, 1.0f / 24.0f));
        p = hn::MulAdd(p, f, hn::Set(df, 1.0f / 6.0f));
        p = hn::MulAdd(p, f, hn::Set(df, 0.5f));
        p = hn::MulAdd(p, f, hn::Set(df, 1.0f));
        p = hn::MulAdd(p, f, hn::Set(df, 1.0f));
    }
    const auto scale =
        hn::ShiftLeft<23>(hn::Add(hn::BitCast(di, shifted), hn::Set(di, 127 - kShifterBits)));
    return hn::Mul(p, hn::BitCast(df, scale));
}

// cos(2 pi c), c in turns (|c| < 2^22): y = c - round(c) in [-1/2, 1/2] exactly, and
// cos(2 pi y) = sin(2 pi v) with v = 1/4 - |y| in [-1/4, 1/4], by the Taylor polynomial of
// degree 13 of sin on [-pi/2, pi/2] (truncation below 7e-10). The kernels' phases are F . d in
// turns, so this needs no multiplication by 2 pi and no quadrant logic: about half the
// operations of Highway's Cos.
HWY_INLINE VF CosTurns(VF c) {
    const DF df;
    const VF y = hn::Sub(c, RoundSmall(c));
    const VF u = hn::Mul(hn::Sub(hn::Set(df, 0.25f), hn::Abs(y)), hn::Set(df, kTwoPi));
    const VF z = hn::Mul(u, u);
    VF p;
    if constexpr (kShortChains) {
        // Estrin's scheme in z, as in ExpNonPositive.
        const VF z2 = hn::Mul(z, z);
        const VF z4 = hn::Mul(z2, z2);
        const VF c35 = hn::MulAdd(z, hn::Set(df, 1.0f / 120.0f), hn::Set(df, -1.0f / 6.0f));
        const VF c79 = hn::MulAdd(z, hn::Set(df, 1.0f / 362880.0f), hn::Set(df, -1.0f / 5040.0f));
        const VF c1113 =
            hn::MulAdd(z, hn::Set(df, 1.0f / 6227020800.0f), hn::Set(df, -1.0f / 39916800.0f));
        const VF high = hn::MulAdd(z2, hn::Set(df, -1.0f / 1307674368000.0f), c1113);
        p = hn::MulAdd(z4, high, hn::MulAdd(z2, c79, c35));
    } else {
        p = hn::MulAdd(hn::Set(df, -1.0f / 1307674368000.0f), z, hn::Set(df, 1.0f / 6227020800.0f));
        p = hn::MulAdd(p, z, hn::Set(df, -1.0f / 39916800.0f));
        p = hn::MulAdd(p, z, hn::Set(df, 1.0f / 362880.0f));
        p = hn::MulAdd(p, z, hn::Set(df, -1.0f / 5040.0f));
        p = hn::MulAdd(p, z, hn::Set(df, 1.0f / 120.0f));
        p = hn::MulAdd(p, z, hn::Set(df, -1.0f / 6.0f));
    }
    return hn::MulAdd(hn::Mul(p, z), u, u);
}

// A filtered kernel's w exp(-t) cos(phase), phase in radians; t is clamped so that dropped lanes
// cannot overflow anything.
HWY_INLINE VF KernelValue(VF w, VF t, VF phase) {
    const DF df;
    const VF turns = hn::Mul(phase, hn::Set(df, 0.159154943091895336f));  // 1 / (2 pi)
    return hn::Mul(hn::Mul(w, ExpNonPositive(hn::Neg(hn::Min(t, hn::Set(df, 80.0f))))),
                   CosTurns(turns));
}

// The frequency vector F0 (cos w0, sin w0) of impulses with draws (angle, freq).
template <NoiseType kType>
HWY_INLINE void FrequencyOf(const NoiseConstants& k, VF angle, VF freq, VF& fx, VF& fy) {
    const DF df;
    if constexpr (kType == NoiseType::Anisotropic) {
        fx = hn::Set(df, k.fx0);
        fy = hn::Set(df, k.fy0);
    } else {
        const VF f = kType == NoiseType::BandLimited ? freq : hn::Set(df, k.F0);
        VF sine, cosine;
        SinCos(angle, sine, cosine);
        fx = hn::Mul(f, cosine);
        fy = hn::Mul(f, sine);
    }
}

// Replaces the (angle, F0) draws that gathering stores in the fx and fy arrays by the
// frequency vector, over [0, n) with n a multiple of the lane count.
template <NoiseType kType>
HWY_INLINE void FinishFrequencies(const NoiseConstants& k, float* HWY_RESTRICT fx,
                                  float* HWY_RESTRICT fy, std::size_t n) {
    const DF df;
    for (std::size_t i = 0; i < n; i += hn::Lanes(df)) {
        VF x, y;
        FrequencyOf<kType>(k, hn::Load(df, fx + i), hn::Load(df, fy + i), x, y);
        hn::Store(x, df, fx + i);
        hn::Store(y, df, fy + i);
    }
}

// n rounded up to whole vectors of this target: gathered arrays are padded to kImpulseBlock
// lanes (the widest target's), but the sums need only their own width, a vector less per
// sum on average on 8-lane targets.
HWY_INLINE std::size_t PaddedToLanes(std::size_t n) {
    const std::size_t lanes = hn::Lanes(DF());
    return (n + lanes - 1) / lanes * lanes;
}

// Zeroes dst[from, to), to - from < kMaxLanes (the padding after a gather).
HWY_INLINE void ZeroTail(float* HWY_RESTRICT dst, std::size_t from, std::size_t to) {
    const DF df;
    for (std::size_t i = from; i < to; i += hn::Lanes(df))
        hn::StoreU(hn::Zero(df), df, dst + i);
}

// ------------------------------------------------------------------ neighbourhood

// The cell offsets (di, dj) of a (2e + 1)^2 neighbourhood, rows from the lowest, as
// evaluateScalar loops over them; padded with zeros to a multiple of kMaxLanes.
struct CellOffsets {
    alignas(64) std::int32_t di[kMaxCells + kMaxLanes];
    alignas(64) std::int32_t dj[kMaxCells + kMaxLanes];
};

constexpr CellOffsets makeCellOffsets(int extent) {
    CellOffsets t{};
    std::size_t c = 0;
    for (int dj = -extent; dj <= extent; ++dj) {
        for (int di = -extent; di <= extent; ++di, ++c) {
            t.di[c] = di;
            t.dj[c] = dj;
        }
    }
    return t;
}

inline constexpr CellOffsets kCellOffsets[kMaxExtent + 1] = {makeCellOffsets(0), makeCellOffsets(1),
                                                             makeCellOffsets(2), makeCellOffsets(3),
                                                             makeCellOffsets(4)};

// Gathers the impulses within sqrt(cullRadius2) of x from its (2 extent + 1)^2 cells (see
// gatherNeighbourhood in neighbourhood.h). Stores dx, dy, weight and the raw frequency draws
// (angle in the fx array, freq in the fy array); FinishFrequencies turns them into F.
// GatherRaw's optional second cut: refine(d2, block) returns the lanes to keep of those
// within the cull radius (the filtered evaluator drops kernels its amplitude cut will drop).
struct NoRefine {};

template <NoiseType kType, class Refine = NoRefine>
HWY_INLINE void GatherRaw(const NoiseConstants& k, glm::vec2 x, float cullRadius2, int extent,
                          NeighbourhoodImpulses& out, const Refine& refine = {}) {
    const DF df;
    const DI di;
    const DU du;
    const std::size_t lanes = hn::Lanes(df);
    extent = std::clamp(extent, 0, kMaxExtent);
    const int side = 2 * extent + 1;
    const auto cells = static_cast<std::size_t>(side * side);
    out.reserve(cells * static_cast<std::size_t>(k.cap));

    // As evaluateScalar: xc = x / r, base = floor(xc), frac = xc - base.
    const float xcx = x.x / k.r, xcy = x.y / k.r;
    const float basex = std::floor(xcx), basey = std::floor(xcy);
    const float fracx = xcx - basex, fracy = xcy - basey;
    const int cx = static_cast<int>(basex), cy = static_cast<int>(basey);

    // Seeds of the cells, in lanes; a cell that lies wholly beyond the cut gets the empty
    // stream (seed 0) instead. Its nearest point is (ex, ey) cells away; every impulse in it
    // has (dx^2 + dy^2) / r^2 >= ex^2 + ey^2 up to a few float roundings (~1e-6), far inside
    // the 1e-4 margin, so the cut would drop all of them anyway.
    const CellOffsets& offsets = kCellOffsets[extent];
    const float reach2 = cullRadius2 / k.r2 * (1.0f + 1e-4f);
    const VF fx = hn::Set(df, fracx), fy = hn::Set(df, fracy);
    const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    // Only the cells within reach are drawn, packed (in order) so that fewer lanes idle.
    HWY_ALIGN std::uint32_t seeds[kMaxCells + 2 * kMaxLanes];
    // Per live cell, as evaluateScalar: frac - (di, dj), the point's offset from its corner.
    HWY_ALIGN float cellOx[kMaxCells + 2 * kMaxLanes];
    HWY_ALIGN float cellOy[kMaxCells + 2 * kMaxLanes];
    HWY_ALIGN std::int32_t counts[kMaxCells + kMaxLanes];
    HWY_ALIGN std::uint32_t states[kMaxCells + kMaxLanes];
    std::size_t liveCells = 0;
    for (std::size_t i = 0; i < cells; i += lanes) {
        const auto oi = hn::Load(di, offsets.di + i), oj = hn::Load(di, offsets.dj + i);
        const VU seed = CellSeedsV(k, hn::BitCast(du, hn::Add(hn::Set(di, cx), oi)),
                                   hn::BitCast(du, hn::Add(hn::Set(di, cy), oj)));
        const VF oiF = hn::ConvertTo(df, oi), ojF = hn::ConvertTo(df, oj);
        const VF ex = hn::Max(zero, hn::Max(hn::Sub(oiF, fx), hn::Sub(fx, hn::Add(oiF, one))));
        const VF ey = hn::Max(zero, hn::Max(hn::Sub(ojF, fy), hn::Sub(fy, hn::Add(ojF, one))));
        const VF near2 = hn::Add(hn::Mul(ex, ex), hn::Mul(ey, ey));
        const KeptLanes kept(
            hn::And(hn::FirstN(df, cells - i), hn::Le(near2, hn::Set(df, reach2))));
        kept.append(seed, seeds + liveCells);
        kept.append(hn::Sub(fx, oiF), cellOx + liveCells);
        kept.append(hn::Sub(fy, ojF), cellOy + liveCells);
        liveCells += kept.count();
    }
    for (std::size_t i = liveCells; i < liveCells + kMaxLanes; i += lanes) {
        hn::StoreU(hn::Zero(du), du, seeds + i);
    }
    PoissonCounts(k, seeds, liveCells, counts, states);

    float* HWY_RESTRICT dx = out.dx();
    float* HWY_RESTRICT dy = out.dy();
    float* weight = out.weight();  // not restrict: states below is the same memory
    float* HWY_RESTRICT angle = out.fx();
    float* HWY_RESTRICT freq = out.fy();
    // The same memory as weight: each state is read before its lane's weight is stored.
    std::uint32_t* impulseStates = reinterpret_cast<std::uint32_t*>(weight);
    const VF r = hn::Set(df, k.r);
    const VF cull = hn::Set(df, cullRadius2);
    std::size_t n = 0;
    for (std::size_t l = 0; l < liveCells; ++l) {
        if (counts[l] == 0) continue;
        // As evaluateScalar: dx = (frac.x - di - u) r, d2 = dx dx + dy dy.
        const VF ox = hn::Set(df, cellOx[l]);
        const VF oy = hn::Set(df, cellOy[l]);
        DrawCellImpulses<kType>(k, states[l], counts[l], [&](const ImpulseBlock& b) {
            const VF ddx = OffsetTimesR(ox, b.u32, r);
            const VF ddy = OffsetTimesR(oy, b.v32, r);
            const VF d2 = hn::Add(hn::Mul(ddx, ddx), hn::Mul(ddy, ddy));
            MF keep = hn::And(b.valid, hn::Lt(d2, cull));
            if constexpr (!std::is_same_v<Refine, NoRefine>) {
                keep = hn::And(keep, refine(d2, b));
            }
            // The weight, angle and frequency are drawn below for the kept impulses only
            // (about a third of those drawn), from their states, kept in the weight array.
            const KeptLanes kept(keep);
            kept.append(ddx, dx + n);
            kept.append(ddy, dy + n);
            kept.append(b.state, impulseStates + n);
            n += kept.count();
        });
    }
    const std::size_t block = NeighbourhoodImpulses::kImpulseBlock;
    const std::size_t padded = (n + block - 1) / block * block;
    const std::size_t vectors = PaddedToLanes(n);
    ZeroTail(dx, n, padded);
    ZeroTail(dy, n, padded);
    for (std::size_t i = 0; i < vectors; i += lanes) {
        const LaterDraws d = DrawsAfterU<kType>(k, hn::Load(du, impulseStates + i));
        hn::Store(hn::IfThenElseZero(hn::FirstN(df, n - i), d.weight), df, weight + i);
        hn::Store(d.angle, df, angle + i);
        hn::Store(d.freq, df, freq + i);
    }
    for (float* a : {weight, angle, freq})
        ZeroTail(a, vectors, padded);
    out.count = n;
    out.paddedCount = padded;
}

template <NoiseType kType>
HWY_INLINE void GatherT(const NoiseConstants& k, glm::vec2 x, float cullRadius2, int extent,
                        NeighbourhoodImpulses& out) {
    GatherRaw<kType>(k, x, cullRadius2, extent, out);
    FinishFrequencies<kType>(k, out.fx(), out.fy(), out.paddedCount);
}

// The body of gatherNeighbourhood(): see neighbourhood.h.
HWY_INLINE void Gather(const NoiseConstants& k, glm::vec2 x, float cullRadius2, int extent,
                       NeighbourhoodImpulses& out) {
    switch (k.type) {
        case NoiseType::Anisotropic:
            return GatherT<NoiseType::Anisotropic>(k, x, cullRadius2, extent, out);
        case NoiseType::Isotropic:
            return GatherT<NoiseType::Isotropic>(k, x, cullRadius2, extent, out);
        case NoiseType::BandLimited:
            return GatherT<NoiseType::BandLimited>(k, x, cullRadius2, extent, out);
    }
}

// ------------------------------------------------------------------ kernel sums

// The sum of term(i) over the vectors i = 0, Lanes, ... below n, reduced to a scalar. Two
// independent chains of additions: a point has only a few vectors of kernels, so the
// additions' latency, not their count, is what costs.
template <class Term>
HWY_INLINE float SumVectors(std::size_t n, Term&& term) {
    const DF df;
    const std::size_t lanes = hn::Lanes(df);
    VF sum0 = hn::Zero(df), sum1 = hn::Zero(df);
    std::size_t i = 0;
    for (; i + 2 * lanes <= n; i += 2 * lanes) {
        sum0 = hn::Add(sum0, term(i));
        sum1 = hn::Add(sum1, term(i + lanes));
    }
    for (; i < n; i += lanes)
        sum0 = hn::Add(sum0, term(i));
    return hn::GetLane(hn::SumOfLanes(df, hn::Add(sum0, sum1)));
}

// 1 - s clamped at 0 (window.h): the smooth window is its square, its derivative in s -2 times it.
HWY_INLINE VF WindowComplement(VF s) {
    const DF df;
    return hn::Max(hn::Sub(hn::Set(df, 1.0f), s), hn::Zero(df));
}

// The smooth window (1 - d2 / r^2)^2 of squared distances d2.
HWY_INLINE VF WindowOfSquaredDistance(const NoiseConstants& k, VF d2) {
    const VF m = WindowComplement(hn::Mul(d2, hn::Set(DF(), k.invR2)));
    return hn::Mul(m, m);
}

// w exp(-pi a^2 |d|^2) cos(2 pi F . d) of the gathered impulses [j, j + Lanes), the envelope
// times the smooth window when the noise has one.
template <NoiseType kType>
HWY_INLINE VF KernelTerms(const NoiseConstants& k, NeighbourhoodImpulses& imp, std::size_t j) {
    const DF df;
    const VF x = hn::Load(df, imp.dx() + j), y = hn::Load(df, imp.dy() + j);
    VF fx, fy;
    FrequencyOf<kType>(k, hn::Load(df, imp.fx() + j), hn::Load(df, imp.fy() + j), fx, fy);
    const VF d2 = hn::Add(hn::Mul(x, x), hn::Mul(y, y));
    const VF turns = hn::MulAdd(fx, x, hn::Mul(fy, y));
    VF envelope = ExpNonPositive(hn::Mul(hn::Set(df, -k.piA2), d2));
    if (k.smooth) envelope = hn::Mul(envelope, WindowOfSquaredDistance(k, d2));
    return hn::Mul(hn::Mul(hn::Load(df, imp.weight() + j), envelope), CosTurns(turns));
}

// K sum_i w_i exp(-pi a^2 |d_i|^2) cos(2 pi F_i . d_i) over impulses from GatherRaw (cut
// already), with the frequency vectors made from the raw draws on the fly.
template <NoiseType kType>
HWY_INLINE float SumKernels(const NoiseConstants& k, NeighbourhoodImpulses& imp) {
    return k.K * SumVectors(PaddedToLanes(imp.count),
                            [&](std::size_t i) { return KernelTerms<kType>(k, imp, i); });
}

template <NoiseType kType>
HWY_INLINE float EvaluatePointT(const NoiseConstants& k, glm::vec2 x,
                                NeighbourhoodImpulses& scratch) {
    GatherRaw<kType>(k, x, k.r2, 1, scratch);
    return SumKernels<kType>(k, scratch);
}

HWY_INLINE float EvaluatePointImpl(const NoiseConstants& k, glm::vec2 x,
                                   NeighbourhoodImpulses& scratch) {
    switch (k.type) {
        case NoiseType::Anisotropic:
            return EvaluatePointT<NoiseType::Anisotropic>(k, x, scratch);
        case NoiseType::Isotropic:
            return EvaluatePointT<NoiseType::Isotropic>(k, x, scratch);
        case NoiseType::BandLimited:
            return EvaluatePointT<NoiseType::BandLimited>(k, x, scratch);
    }
    return 0.0f;
}

// ------------------------------------------------------------------ rows

// Cell columns whose streams are drawn together (3 cells each) in evaluateRow.
inline constexpr int kRowChunkColumns = 32;

// evaluateRow for a step along x (step.y == 0, 0 < |step.x| < r / 2, coordinates within
// +-2^22 r; the caller checks). Each cell of the band the row crosses is drawn once; each of
// its impulses adds its kernel to the pixels of its support, vectorised across pixels. A
// pixel's sum runs over its 3x3 cells in a fixed order (columns ascending, rows ascending,
// stream order), so its value depends on nothing but its own position: not on the row's
// length, where it starts, or how an image is split into rows.
template <NoiseType kType>
HWY_INLINE void EvaluateRowT(const NoiseConstants& k, glm::vec2 start, float stepX,
                             float* HWY_RESTRICT out, std::size_t n, RowScratch& s) {
    const DF df;
    const DI di;
    const std::size_t lanes = hn::Lanes(df);
    const std::size_t padded = n + 2 * kMaxLanes;
    float* HWY_RESTRICT frac = s.frac.ensure(padded);
    float* HWY_RESTRICT cellRel = s.cellRel.ensure(padded);
    float* HWY_RESTRICT acc = s.acc.ensure(padded);
    std::int32_t* HWY_RESTRICT cellIndex = s.cellIndex.ensure(padded);

    // Pixels in ascending x: sorted index j is pixel i = j (step > 0) or n - 1 - j.
    const bool ascending = stepX > 0.0f;
    const VF vr = hn::Set(df, k.r);
    const VF vStart = hn::Set(df, start.x);
    const VF vStep = hn::Set(df, stepX);
    for (std::size_t j = 0; j < n; j += lanes) {
        const auto jj = hn::Iota(di, static_cast<std::int32_t>(j));
        const auto ii = ascending ? jj : hn::Sub(hn::Set(di, static_cast<std::int32_t>(n - 1)), jj);
        // As the caller's start + float(i) * step, then evaluateScalar's x / r, floor, frac.
        const VF xs = hn::Add(vStart, hn::Mul(hn::ConvertTo(df, ii), vStep));
        const VF xc = hn::Div(xs, vr);
        const VF base = hn::Floor(xc);
        hn::Store(hn::Sub(xc, base), df, frac + j);
        hn::Store(hn::ConvertTo(di, base), di, cellIndex + j);
    }
    const std::int32_t cellMin = cellIndex[0], cellMax = cellIndex[n - 1];
    for (std::size_t j = 0; j < n; ++j)
        cellRel[j] = static_cast<float>(cellIndex[j] - cellMin);
    std::fill(frac + n, frac + padded, 0.0f);
    std::fill(cellRel + n, cellRel + padded, 0.0f);
    std::fill(acc, acc + padded, 0.0f);

    const float yc = start.y / k.r;
    const float baseY = std::floor(yc);
    const float fracY = yc - baseY;
    const auto cellY = static_cast<std::int32_t>(baseY);

    // Index window of an impulse, from its position; the exact cut decides inside it. Its
    // margin covers the rounding of pixel positions and of x / r (a few 1e-7 relative).
    const double as = std::abs(static_cast<double>(stepX));
    const double firstX =
        std::min(static_cast<double>(start.x),
                 static_cast<double>(start.x + static_cast<float>(n - 1) * stepX));
    const double reach =
        static_cast<double>(k.r) * (1.0 + 1e-5) +
        4e-6 * (std::abs(static_cast<double>(start.x)) + static_cast<double>(n) * as);

    const int maxColumnImpulses = 3 * k.cap;
    const std::size_t columnCapacity = static_cast<std::size_t>(maxColumnImpulses) + 2 * kMaxLanes;
    float* HWY_RESTRICT impU = s.u.ensure(columnCapacity);
    float* HWY_RESTRICT impDy = s.dy.ensure(columnCapacity);
    float* HWY_RESTRICT impW = s.weight.ensure(columnCapacity);
    float* HWY_RESTRICT impFx = s.fx.ensure(columnCapacity);
    float* HWY_RESTRICT impFy = s.fy.ensure(columnCapacity);
    const std::size_t chunkCells = 3 * kRowChunkColumns + kMaxLanes;
    std::int32_t* HWY_RESTRICT chunkX = s.cellX.ensure(chunkCells);
    std::int32_t* HWY_RESTRICT chunkY = s.cellY.ensure(chunkCells);
    std::int32_t* HWY_RESTRICT counts = s.counts.ensure(chunkCells);
    std::uint32_t* HWY_RESTRICT seeds = s.seeds.ensure(chunkCells);
    std::uint32_t* HWY_RESTRICT states = s.states.ensure(chunkCells);

    const VF vr2 = hn::Set(df, k.r2);
    const VF minusPiA2 = hn::Set(df, -k.piA2);
    std::size_t lo = 0, hi = 0;  // pixels whose cell column is within 1 of column c
    for (std::int32_t chunk = cellMin - 1; chunk <= cellMax + 1; chunk += kRowChunkColumns) {
        const int columns = std::min(kRowChunkColumns, cellMax + 2 - chunk);
        std::size_t cells = 0;
        for (int col = 0; col < columns; ++col) {
            for (int dj = -1; dj <= 1; ++dj, ++cells) {
                chunkX[cells] = chunk + col;
                chunkY[cells] = cellY + dj;
            }
        }
        std::fill(chunkX + cells, chunkX + cells + kMaxLanes, 0);  // read, then masked off
        std::fill(chunkY + cells, chunkY + cells + kMaxLanes, 0);
        CellSeeds(k, chunkX, chunkY, cells, seeds);
        PoissonCounts(k, seeds, cells, counts, states);

        for (int col = 0; col < columns; ++col) {
            const std::int32_t c = chunk + col;
            while (lo < n && cellIndex[lo] < c - 1)
                ++lo;
            while (hi < n && cellIndex[hi] <= c + 1)
                ++hi;
            if (lo >= hi) continue;

            // The column's impulses that reach the row: dy^2 < r^2 (dx^2 >= 0 cannot help).
            std::size_t m = 0;
            for (int dj = -1; dj <= 1; ++dj) {
                const std::size_t cell = static_cast<std::size_t>(3 * col + dj + 1);
                if (counts[cell] == 0) continue;
                const VF oy = hn::Set(df, fracY - static_cast<float>(dj));
                DrawCellImpulses<kType>(k, states[cell], counts[cell], [&](const ImpulseBlock& b) {
                    const VF ddy = OffsetTimesR(oy, b.v32, vr);
                    const KeptLanes kept(hn::And(b.valid, hn::Lt(hn::Mul(ddy, ddy), vr2)));
                    kept.append(hn::Mul(b.u32, hn::Set(df, 0x1p-32f)), impU + m);
                    kept.append(ddy, impDy + m);
                    kept.append(b.weight, impW + m);
                    if constexpr (kType != NoiseType::Anisotropic) kept.append(b.angle, impFx + m);
                    if constexpr (kType == NoiseType::BandLimited) kept.append(b.freq, impFy + m);
                    m += kept.count();
                });
            }
            if (m == 0) continue;
            const std::size_t mPadded = (m + lanes - 1) / lanes * lanes;
            ZeroTail(impFx, m, mPadded);
            ZeroTail(impFy, m, mPadded);
            FinishFrequencies<kType>(k, impFx, impFy, mPadded);

            const VF cF = hn::Set(df, static_cast<float>(c - cellMin));
            for (std::size_t q = 0; q < m; ++q) {
                const float u = impU[q], dy = impDy[q];
                const double centre = (static_cast<double>(c) + u) * k.r;
                const double jFrom = std::floor((centre - reach - firstX) / as) - 1.0;
                const double jTo = std::ceil((centre + reach - firstX) / as) + 2.0;
                const std::size_t j0 = static_cast<std::size_t>(
                    std::clamp(jFrom, static_cast<double>(lo), static_cast<double>(hi)));
                const std::size_t j1 = static_cast<std::size_t>(
                    std::clamp(jTo, static_cast<double>(lo), static_cast<double>(hi)));
                if (j0 >= j1) continue;
                const VF vu = hn::Set(df, u);
                const VF dy2 = hn::Set(df, dy * dy);
                const VF fxv = hn::Set(df, impFx[q]);
                const VF fydy = hn::Set(df, impFy[q] * dy);
                const VF w = hn::Set(df, impW[q]);
                for (std::size_t j = j0; j < j1; j += lanes) {
                    // As evaluateScalar: dx = (frac - (c - own cell) - u) r, d2 = dx^2 + dy^2.
                    const VF cellOffset = hn::Sub(cF, hn::LoadU(df, cellRel + j));
                    const VF dx =
                        hn::Mul(hn::Sub(hn::Sub(hn::LoadU(df, frac + j), cellOffset), vu), vr);
                    const VF d2 = hn::Add(hn::Mul(dx, dx), dy2);
                    const MF inside = hn::And(hn::Lt(d2, vr2), hn::FirstN(df, j1 - j));
                    VF envelope = ExpNonPositive(hn::Mul(minusPiA2, d2));
                    if (k.smooth) envelope = hn::Mul(envelope, WindowOfSquaredDistance(k, d2));
                    const VF value =
                        hn::Mul(hn::Mul(w, envelope), CosTurns(hn::MulAdd(fxv, dx, fydy)));
                    const VF sum =
                        hn::Add(hn::LoadU(df, acc + j), hn::IfThenElseZero(inside, value));
                    hn::StoreU(sum, df, acc + j);
                }
            }
        }
    }
    for (std::size_t j = 0; j < n; ++j)
        out[ascending ? j : n - 1 - j] = k.K * acc[j];
}

HWY_INLINE void EvaluateRowImpl(const NoiseConstants& k, glm::vec2 start, float stepX,
                                float* HWY_RESTRICT out, std::size_t n, RowScratch& s) {
    switch (k.type) {
        case NoiseType::Anisotropic:
            return EvaluateRowT<NoiseType::Anisotropic>(k, start, stepX, out, n, s);
        case NoiseType::Isotropic:
            return EvaluateRowT<NoiseType::Isotropic>(k, start, stepX, out, n, s);
        case NoiseType::BandLimited:
            return EvaluateRowT<NoiseType::BandLimited>(k, start, stepX, out, n, s);
    }
}

// ------------------------------------------------------------------ exported entry points

inline const char* TargetNameImpl() {
    return hwy::TargetName(HWY_TARGET);
}

}  // namespace gabor::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // GABOR_NOISE_SIMD_INL_H_
