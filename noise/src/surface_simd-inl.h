// Per-target SIMD code of surface, sliced and solid noise: 3D cell seeds, Poisson counts and
// impulses drawn in vector lanes (LCG jump-ahead), gathering the impulses that pass the first
// cut (the sphere |d| < r, or the filtered support ellipsoid), and the kernel sums. Included once
// per Highway target through foreach_target.h (by surface_fast.cpp).
//
// As in the 2D fast paths (noise_simd-inl.h, whose seeds, Poisson and sin/cos pieces are reused
// here), every quantity the scalar reference compares against a cut (offsets, |d|^2, the frame
// coordinates and the envelope exponent u) is computed with the same float operations in the same
// order and without contraction, so both keep and drop the same impulses; values differ by the
// rounding of exp, cos, sin and of the sum's order.

#if defined(GABOR_SURFACE_SIMD_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef GABOR_SURFACE_SIMD_INL_H_
#undef GABOR_SURFACE_SIMD_INL_H_
#else
#define GABOR_SURFACE_SIMD_INL_H_
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "noise_simd-inl.h"
#include "solid_internal.h"
#include "surface_simd.h"

HWY_BEFORE_NAMESPACE();
namespace gabor::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Cells whose streams are drawn together; their impulses are gathered and summed per batch.
inline constexpr std::size_t kCellBatch = 64;

// ------------------------------------------------------------------ seeds

HWY_INLINE VU Spread3V(VU v) {
    const DU du;
    v = hn::And(v, hn::Set(du, 0x3ffu));
    v = hn::And(hn::Or(v, hn::ShiftLeft<16>(v)), hn::Set(du, 0x030000ffu));
    v = hn::And(hn::Or(v, hn::ShiftLeft<8>(v)), hn::Set(du, 0x0300f00fu));
    v = hn::And(hn::Or(v, hn::ShiftLeft<4>(v)), hn::Set(du, 0x030c30c3u));
    return hn::And(hn::Or(v, hn::ShiftLeft<2>(v)), hn::Set(du, 0x09249249u));
}

// cellSeed3D (gabor/random.h) of cells (x, y, z) in lanes.
HWY_INLINE VU CellSeeds3DV(const Lattice3D& l, VU x, VU y, VU z) {
    const DU du;
    const VU offset = hn::Set(du, l.seed);
    VU s;
    if (l.seeding == Seeding::Paper) {
        s = hn::Add(hn::Or(hn::Or(Spread3V(x), hn::ShiftLeft<1>(Spread3V(y))),
                           hn::ShiftLeft<2>(Spread3V(z))),
                    offset);
    } else {
        const VU golden = hn::Set(du, 0x9e3779b1u);
        VU h = MixBitsV(du, hn::Add(z, offset));
        h = MixBitsV(du, hn::Xor(y, hn::Mul(h, golden)));
        h = MixBitsV(du, hn::Xor(x, hn::Mul(h, golden)));
        s = MixBitsV(du, hn::Add(h, offset));
    }
    return hn::IfThenElse(hn::Eq(s, hn::Zero(du)), hn::Set(du, 1u), s);
}

// seeds[i] for i < n, and 0 (an empty stream) up to the next multiple of kMaxLanes; the cell
// arrays must be readable that far.
HWY_INLINE void CellSeeds3D(const Lattice3D& l, const std::int32_t* HWY_RESTRICT cx,
                            const std::int32_t* HWY_RESTRICT cy,
                            const std::int32_t* HWY_RESTRICT cz, std::size_t n,
                            std::uint32_t* HWY_RESTRICT seeds) {
    const DU du;
    const std::size_t lanes = hn::Lanes(du);
    const std::size_t end = (n + kMaxLanes - 1) / kMaxLanes * kMaxLanes;
    for (std::size_t i = 0; i < end; i += lanes) {
        const VU x = hn::LoadU(du, reinterpret_cast<const std::uint32_t*>(cx + i));
        const VU y = hn::LoadU(du, reinterpret_cast<const std::uint32_t*>(cy + i));
        const VU z = hn::LoadU(du, reinterpret_cast<const std::uint32_t*>(cz + i));
        const auto valid = hn::FirstN(du, i < n ? n - i : 0);
        hn::StoreU(hn::IfThenElseZero(valid, CellSeeds3DV(l, x, y, z)), du, seeds + i);
    }
}

// ------------------------------------------------------------------ impulses

// |d|^2 as the scalar references compute it: (dx dx + dy dy) + dz dz.
HWY_INLINE VF SquaredLength(VF dx, VF dy, VF dz) {
    return hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
}

// The positions of a block of up to Lanes impulses of one cell, as drawImpulse draws them,
// kept as the integers float(state) = u 2^32 (OffsetTimesR turns them into offsets), and each
// lane's stream state at its u draw. The other draws (weight, magnitude, orientation) are made
// from that state only for the impulses that pass the cut (DrawsOf): about one in five.
struct Block3D : PlaneBlock {
    VF w32;
};

template <ImpulseOrientation kO, bool kMag>
constexpr int drawsPerImpulse3D() {
    return 4 + (kMag ? 1 : 0) +
           (kO == ImpulseOrientation::Sphere       ? 2
            : kO == ImpulseOrientation::PlaneAngle ? 1
                                                   : 0);
}

template <ImpulseOrientation kO, bool kMag, class Sink>
HWY_INLINE void DrawCell3D(std::uint32_t state, int count, Sink&& sink) {
    const DF df;
    const JumpTable3D& jump = kJumpTables3D[drawsPerImpulse3D<kO, kMag>() - 4];
    ForEachImpulseBlock(jump, state, count, [&](VU base, MF valid) GABOR_ALWAYS_INLINE {
        Block3D b;
        DrawPlane(jump, base, valid, b);
        b.w32 = hn::ConvertTo(df, DrawState(jump, base, 2));
        sink(b);
    });
}

// The draws after the position of impulses whose u-draw states are `state`, as drawImpulse
// makes them (the k-th draw after u is state a^k); lanes past `valid` get weight 0.
struct Draws3D {
    VF weight, magnitude, o0, o1;
};

template <ImpulseOrientation kO, bool kMag>
HWY_INLINE Draws3D DrawsOf(const Lattice3D& l, VU state, MF valid) {
    const DF df;
    const DU du;
    auto draw = [&](int k) GABOR_ALWAYS_INLINE {
        return hn::ConvertTo(df, hn::Mul(state, hn::Set(du, lcgPower(k))));
    };
    const VF scale = hn::Set(df, 0x1p-32f);
    // lo + span u as uniformSpan computes it (no fusion); -1 + 2 u as one exact-product FMA.
    auto span = [&](VF u32, float lo, float width) GABOR_ALWAYS_INLINE {
        return hn::Add(hn::Set(df, lo), hn::Mul(hn::Set(df, width), hn::Mul(u32, scale)));
    };
    auto signedUnit = [&](VF u32) GABOR_ALWAYS_INLINE {
        return hn::MulAdd(u32, hn::Set(df, 0x1p-31f), hn::Set(df, -1.0f));
    };
    Draws3D d;
    d.weight = hn::IfThenElseZero(valid, signedUnit(draw(3)));
    int k = 4;
    if constexpr (kMag) {
        d.magnitude = span(draw(k++), l.magnitudeLo, l.magnitudeSpan);
    } else {
        d.magnitude = hn::Set(df, l.magnitude);
    }
    d.o0 = hn::Zero(df);
    d.o1 = hn::Zero(df);
    if constexpr (kO == ImpulseOrientation::Sphere) {
        d.o0 = signedUnit(draw(k));
        d.o1 = hn::Mul(hn::Set(df, kTwoPiF), hn::Mul(draw(k + 1), scale));
    } else if constexpr (kO == ImpulseOrientation::PlaneAngle) {
        d.o0 = span(draw(k), l.angleLo, l.angleSpan);
    }
    return d;
}

// Impulses gathered from a batch of cells: (a0, a1, a2) = (dx, dy, dz) for the sphere cut, (a0,
// a1, a2, a3) = (x, y, h, u) for the ellipsoid cut, and their u-draw states.
struct Gathered {
    float* a[4];
    std::uint32_t* state;
    std::size_t count = 0, padded = 0;
};

HWY_INLINE Gathered Buffers(Scratch3D& s, std::size_t capacity) {
    Gathered g;
    g.a[0] = s.a0.ensure(capacity);
    g.a[1] = s.a1.ensure(capacity);
    g.a[2] = s.a2.ensure(capacity);
    g.a[3] = s.a3.ensure(capacity);
    g.state = s.impulseStates.ensure(capacity);
    return g;
}

// Draws the positions of the batch's cells' impulses and keeps those inside the first cut.
// kEllipsoid: pi d_t^T Q d_t + pi a^2 h^2 < cutRelative in the job's frame; else |d|^2 < r^2.
template <ImpulseOrientation kO, bool kMag, bool kEllipsoid>
HWY_INLINE void GatherBatch(const Lattice3D& l, const Job3D& job, Scratch3D& s, std::size_t cells,
                            Gathered& g) {
    const DF df;
    const std::int32_t* counts = s.counts.data();
    const std::uint32_t* states = s.states.data();
    const float* ox = s.ox.data();
    const float* oy = s.oy.data();
    const float* oz = s.oz.data();
    const VF r = hn::Set(df, l.r);
    const VF r2 = hn::Set(df, l.r * l.r);
    const VF tx = hn::Set(df, job.t.x), ty = hn::Set(df, job.t.y), tz = hn::Set(df, job.t.z);
    const VF bx = hn::Set(df, job.b.x), by = hn::Set(df, job.b.y), bz = hn::Set(df, job.b.z);
    const VF nx = hn::Set(df, job.n.x), ny = hn::Set(df, job.n.y), nz = hn::Set(df, job.n.z);
    const FootprintFilter::Coefficients* c = kEllipsoid ? &job.footprint->c : nullptr;
    const VF qxx = hn::Set(df, kEllipsoid ? c->qxx : 0.0f);
    const VF qxy2 = hn::Set(df, kEllipsoid ? 2.0f * c->qxy : 0.0f);
    const VF qyy = hn::Set(df, kEllipsoid ? c->qyy : 0.0f);
    const VF piA2 = hn::Set(df, kEllipsoid ? job.footprint->piA2 : 0.0f);
    const VF cutRelative = hn::Set(df, kEllipsoid ? c->cutRelative : 0.0f);
    // Local copies, so that the stores through them need not reload them (they may alias).
    float* HWY_RESTRICT a0 = g.a[0];
    float* HWY_RESTRICT a1 = g.a[1];
    float* HWY_RESTRICT a2 = g.a[2];
    float* HWY_RESTRICT a3 = g.a[3];
    std::uint32_t* HWY_RESTRICT stateOut = g.state;
    std::size_t n = g.count;
    for (std::size_t cell = 0; cell < cells; ++cell) {
        if (counts[cell] == 0) continue;
        const VF vox = hn::Set(df, ox[cell]), voy = hn::Set(df, oy[cell]);
        const VF voz = hn::Set(df, oz[cell]);
        DrawCell3D<kO, kMag>(states[cell], counts[cell], [&](const Block3D& b) {
            const VF dx = OffsetTimesR(vox, b.u32, r);
            const VF dy = OffsetTimesR(voy, b.v32, r);
            const VF dz = OffsetTimesR(voz, b.w32, r);
            if constexpr (kEllipsoid) {
                // As glm::dot: (dx tx + dy ty) + dz tz; u as the scalar evaluators write it.
                const VF q0 = hn::Add(hn::Add(hn::Mul(dx, tx), hn::Mul(dy, ty)), hn::Mul(dz, tz));
                const VF q1 = hn::Add(hn::Add(hn::Mul(dx, bx), hn::Mul(dy, by)), hn::Mul(dz, bz));
                const VF q2 = hn::Add(hn::Add(hn::Mul(dx, nx), hn::Mul(dy, ny)), hn::Mul(dz, nz));
                const VF q3 = hn::Add(
                    hn::Add(hn::Add(hn::Mul(hn::Mul(qxx, q0), q0), hn::Mul(hn::Mul(qxy2, q0), q1)),
                            hn::Mul(hn::Mul(qyy, q1), q1)),
                    hn::Mul(hn::Mul(piA2, q2), q2));
                const KeptLanes kept(hn::And(b.valid, hn::Lt(q3, cutRelative)));
                kept.append(q0, a0 + n);
                kept.append(q1, a1 + n);
                kept.append(q2, a2 + n);
                kept.append(q3, a3 + n);
                kept.append(b.state, stateOut + n);
                n += kept.count();
            } else {
                // |d|^2 is recomputed by the sum from the same offsets, to the same bits.
                const KeptLanes kept(hn::And(b.valid, hn::Lt(SquaredLength(dx, dy, dz), r2)));
                kept.append(dx, a0 + n);
                kept.append(dy, a1 + n);
                kept.append(dz, a2 + n);
                kept.append(b.state, stateOut + n);
                n += kept.count();
            }
        });
    }
    g.count = n;
}

// ------------------------------------------------------------------ kernel sums

struct Dir3 {
    VF x, y, z;
};

// The unit vector of a Sphere draw (z, azimuth), as sphereDirection.
HWY_INLINE Dir3 SphereDir(VF z, VF azimuth) {
    const DF df;
    VF sine, cosine;
    SinCos(azimuth, sine, cosine);
    const VF rho = hn::Sqrt(hn::Max(hn::Zero(df), hn::Sub(hn::Set(df, 1.0f), hn::Mul(z, z))));
    return {hn::Mul(rho, cosine), hn::Mul(rho, sine), z};
}

HWY_INLINE VF Dot(const Dir3& a, VF x, VF y, VF z) {
    return hn::Add(hn::Add(hn::Mul(a.x, x), hn::Mul(a.y, y)), hn::Mul(a.z, z));
}

// The in-plane frequency (fx, fy) of surface kernels in the job's frame and their weight w s
// (s = |v_t| for Sphere draws); ok is false where v is parallel to n.
template <ImpulseOrientation kO>
HWY_INLINE void SurfaceFrequency(const Job3D& job, VF w, VF mag, VF o0, VF o1, VF& fx, VF& fy,
                                 VF& amp, MF& ok) {
    const DF df;
    if constexpr (kO == ImpulseOrientation::Sphere) {
        const Dir3 v = SphereDir(o0, o1);
        const VF vx = Dot(v, hn::Set(df, job.t.x), hn::Set(df, job.t.y), hn::Set(df, job.t.z));
        const VF vy = Dot(v, hn::Set(df, job.b.x), hn::Set(df, job.b.y), hn::Set(df, job.b.z));
        const VF s2 = hn::Add(hn::Mul(vx, vx), hn::Mul(vy, vy));
        ok = hn::Gt(s2, hn::Zero(df));
        const VF sv = hn::Sqrt(hn::Max(s2, hn::Set(df, 1e-30f)));
        fx = hn::Div(hn::Mul(mag, vx), sv);
        fy = hn::Div(hn::Mul(mag, vy), sv);
        amp = hn::Mul(w, sv);
    } else if constexpr (kO == ImpulseOrientation::PlaneAngle) {
        VF sine, cosine;
        SinCos(o0, sine, cosine);
        fx = hn::Mul(mag, cosine);
        fy = hn::Mul(mag, sine);
        amp = w;
        ok = hn::Eq(w, w);
    } else {
        fx = hn::Set(df, job.fx0);
        fy = hn::Set(df, job.fy0);
        amp = w;
        ok = hn::Eq(w, w);
    }
}

// The unit direction of solid kernels: drawn on the sphere, or the job's fixed direction.
template <ImpulseOrientation kO>
HWY_INLINE Dir3 SolidDir(const Job3D& job, VF o0, VF o1) {
    if constexpr (kO == ImpulseOrientation::Sphere) {
        return SphereDir(o0, o1);
    } else {
        const DF df;
        return {hn::Set(df, job.direction.x), hn::Set(df, job.direction.y),
                hn::Set(df, job.direction.z)};
    }
}

// exp(-pi a^2 d2) of unfiltered kernels at squared distance d2, times the smooth window
// (1 - d2 / r^2)^2 when the lattice has one.
HWY_INLINE VF LatticeEnvelope(const Lattice3D& l, const Job3D& job, VF d2) {
    const DF df;
    const VF env = ExpNonPositive(hn::Mul(hn::Set(df, -job.piA2), d2));
    if (!l.smooth) return env;
    const VF m = WindowComplement(hn::Mul(d2, hn::Set(df, l.invR2)));
    return hn::Mul(env, hn::Mul(m, m));
}

// K-free sum over the gathered impulses of one job kind; `kept` counts the kernels inside every
// cut (filtered kinds).
template <Job3DKind kKind, ImpulseOrientation kO, bool kMag>
HWY_INLINE float SumKernels(const Lattice3D& l, const Job3D& job, const Gathered& g,
                            std::size_t& kept) {
    const DF df;
    const std::size_t lanes = hn::Lanes(df);
    const VF twoPi = hn::Set(df, kTwoPiF);
    const VF nx = hn::Set(df, job.n.x), ny = hn::Set(df, job.n.y), nz = hn::Set(df, job.n.z);
    const VF tx = hn::Set(df, job.t.x), ty = hn::Set(df, job.t.y), tz = hn::Set(df, job.t.z);
    const VF bx = hn::Set(df, job.b.x), by = hn::Set(df, job.b.y), bz = hn::Set(df, job.b.z);
    constexpr bool kFiltered =
        kKind == Job3DKind::SurfaceFiltered || kKind == Job3DKind::SlicedFiltered;
    const FootprintFilter::Coefficients* c = kFiltered ? &job.footprint->c : nullptr;
    VF sum = hn::Zero(df);
    std::size_t keptCount = 0;
    for (std::size_t i = 0; i < g.padded; i += lanes) {
        const VF a0 = hn::Load(df, g.a[0] + i), a1 = hn::Load(df, g.a[1] + i);
        const VF a2 = hn::Load(df, g.a[2] + i);
        const MF valid = hn::FirstN(df, i < g.count ? g.count - i : 0);
        const Draws3D d = DrawsOf<kO, kMag>(l, hn::Load(DU(), g.state + i), valid);
        const VF w = d.weight;
        const VF mag = kMag ? d.magnitude : hn::Set(df, job.magnitude);
        const VF o0 = d.o0, o1 = d.o1;
        if constexpr (kKind == Job3DKind::SurfaceUnfiltered) {
            // (a0, a1, a2) = (dx, dy, dz).
            const VF a3 = SquaredLength(a0, a1, a2);
            const VF env = LatticeEnvelope(l, job, a3);
            VF amp, turns;  // the phase in turns (cycles)
            MF ok;
            if constexpr (kO == ImpulseOrientation::Sphere) {
                // Frame-free, as evaluateScalar: v_t . d_t = v.d - (v.n)(d.n) and
                // |v_t|^2 = |v|^2 - (v.n)^2.
                const Dir3 v = SphereDir(o0, o1);
                const VF m = mag;
                const VF vn = Dot(v, nx, ny, nz);
                const VF s2 = hn::Sub(Dot(v, v.x, v.y, v.z), hn::Mul(vn, vn));
                const VF sv = hn::Sqrt(hn::Max(s2, hn::Set(df, 1e-30f)));
                const VF dn = hn::Add(hn::Add(hn::Mul(a0, nx), hn::Mul(a1, ny)), hn::Mul(a2, nz));
                const VF along = hn::Sub(Dot(v, a0, a1, a2), hn::Mul(vn, dn));
                // Where v is parallel to n the phase is meaningless (maybe not even finite): the
                // lane is selected away after the product, so no NaN can reach the sum.
                turns = hn::Div(hn::Mul(m, along), sv);
                ok = hn::Gt(s2, hn::Zero(df));
                amp = hn::Mul(w, sv);
            } else {
                const VF dt = hn::Add(hn::Add(hn::Mul(a0, tx), hn::Mul(a1, ty)), hn::Mul(a2, tz));
                const VF db = hn::Add(hn::Add(hn::Mul(a0, bx), hn::Mul(a1, by)), hn::Mul(a2, bz));
                VF fx, fy;
                SurfaceFrequency<kO>(job, w, mag, o0, o1, fx, fy, amp, ok);
                turns = hn::MulAdd(fx, dt, hn::Mul(fy, db));
            }
            const VF value = hn::Mul(hn::Mul(amp, env), CosTurns(turns));
            sum = hn::Add(sum, hn::IfThenElseZero(ok, value));
        } else if constexpr (kKind == Job3DKind::SolidUnfiltered) {
            const VF a3 = SquaredLength(a0, a1, a2);
            const VF env = LatticeEnvelope(l, job, a3);
            const Dir3 v = SolidDir<kO>(job, o0, o1);
            const VF turns = hn::Mul(mag, Dot(v, a0, a1, a2));
            sum = hn::Add(sum, hn::Mul(hn::Mul(w, env), CosTurns(turns)));
        } else {
            // (a0, a1, a2, a3) = (x, y, h, u): frame coordinates and the envelope exponent.
            const VF a3 = hn::Load(df, g.a[3] + i);
            VF fx, fy, amp, extraPhase = hn::Zero(df);
            MF ok;
            if constexpr (kKind == Job3DKind::SurfaceFiltered) {
                SurfaceFrequency<kO>(job, w, mag, o0, o1, fx, fy, amp, ok);
            } else {
                const VF m = mag;
                const Dir3 v = SolidDir<kO>(job, o0, o1);
                const Dir3 F{hn::Mul(m, v.x), hn::Mul(m, v.y), hn::Mul(m, v.z)};
                fx = Dot(F, tx, ty, tz);
                fy = Dot(F, bx, by, bz);
                extraPhase = hn::Mul(hn::Mul(twoPi, Dot(F, nx, ny, nz)), a2);
                amp = w;
                ok = hn::Eq(w, w);
            }
            const VF e = hn::Add(hn::Add(hn::Mul(hn::Mul(hn::Set(df, c->mxx), fx), fx),
                                         hn::Mul(hn::Mul(hn::Set(df, 2.0f * c->mxy), fx), fy)),
                                 hn::Mul(hn::Mul(hn::Set(df, c->myy), fy), fy));
            const VF t = hn::Add(a3, e);
            if (c->window > 0.0f) {  // the smooth window of u (window.h)
                const VF m = WindowComplement(hn::Mul(a3, hn::Set(df, c->window)));
                amp = hn::Mul(amp, hn::Mul(m, m));
            }
            const MF keep = hn::And(hn::And(ok, hn::Lt(t, hn::Set(df, c->cutAbsolute))), valid);
            keptCount += hn::CountTrue(df, keep);
            const VF gxx = hn::Set(df, c->gxx), gxy = hn::Set(df, c->gxy);
            const VF gyy = hn::Set(df, c->gyy);
            const VF px = hn::Add(hn::Mul(gxx, fx), hn::Mul(gxy, fy));
            const VF py = hn::Add(hn::Mul(gxy, fx), hn::Mul(gyy, fy));
            const VF phase = hn::Add(hn::Add(hn::Mul(px, a0), hn::Mul(py, a1)), extraPhase);
            sum = hn::Add(sum, hn::IfThenElseZero(keep, KernelValue(amp, t, phase)));
        }
    }
    kept += keptCount;
    return hn::GetLane(hn::SumOfLanes(df, sum));
}

// ------------------------------------------------------------------ one evaluation

// The 3 x 3 x 3 cell offsets in forEachNearCell's order (di fastest, then dj, then dk).
inline constexpr std::size_t kNearCellCount = 27;
// Rows padded to whole 64-byte lines (and a vector of slack) so that every row starts aligned:
// NearCells loads them with the aligned Load (a row of 27 + 16 ints put the second at byte 172,
// which UBSan reported and a non-VEX target would fault on).
inline constexpr std::size_t kNearCellRow = (kNearCellCount + kMaxLanes + 15) / 16 * 16;
struct NearCellOffsets {
    alignas(64) std::int32_t d[3][kNearCellRow];
};

constexpr NearCellOffsets makeNearCellOffsets() {
    NearCellOffsets t{};
    for (std::size_t c = 0; c < kNearCellCount; ++c) {
        t.d[0][c] = static_cast<std::int32_t>(c % 3) - 1;
        t.d[1][c] = static_cast<std::int32_t>(c / 3 % 3) - 1;
        t.d[2][c] = static_cast<std::int32_t>(c / 9) - 1;
    }
    return t;
}

inline constexpr NearCellOffsets kNearCellOffsets = makeNearCellOffsets();

// The kept lanes' cells (lp.cell + d) and offsets o packed at the given positions of the batch
// arrays (each needs a vector of slack); returns how many were kept.
template <class VI>
HWY_INLINE std::size_t AppendCells(const KeptLanes& kept, const LatticePoint& lp, VI d0, VI d1,
                                   VI d2, VF o0, VF o1, VF o2, std::int32_t* HWY_RESTRICT cx,
                                   std::int32_t* HWY_RESTRICT cy, std::int32_t* HWY_RESTRICT cz,
                                   float* HWY_RESTRICT ox, float* HWY_RESTRICT oy,
                                   float* HWY_RESTRICT oz) {
    const DI di;
    kept.append(hn::Add(hn::Set(di, lp.cell.x), d0), cx);
    kept.append(hn::Add(hn::Set(di, lp.cell.y), d1), cy);
    kept.append(hn::Add(hn::Set(di, lp.cell.z), d2), cz);
    kept.append(o0, ox);
    kept.append(o1, oy);
    kept.append(o2, oz);
    return kept.count();
}

// forEachNearCell in lanes: the cells and offsets o it would visit, packed in its order into
// the batch arrays (which need a vector of slack); returns their number. The scalar loop's
// branches and clamps were about a tenth of an unfiltered evaluation.
HWY_INLINE std::size_t NearCells(const LatticePoint& lp, std::int32_t* HWY_RESTRICT cx,
                                 std::int32_t* HWY_RESTRICT cy, std::int32_t* HWY_RESTRICT cz,
                                 float* HWY_RESTRICT ox, float* HWY_RESTRICT oy,
                                 float* HWY_RESTRICT oz) {
    const DF df;
    const DI di;
    const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const VF limit = hn::Set(df, 1.0f + 1e-4f);
    std::size_t n = 0;
    for (std::size_t i = 0; i < kNearCellCount; i += hn::Lanes(df)) {
        const auto d0 = hn::Load(di, kNearCellOffsets.d[0] + i);
        const auto d1 = hn::Load(di, kNearCellOffsets.d[1] + i);
        const auto d2 = hn::Load(di, kNearCellOffsets.d[2] + i);
        // As forEachNearCell: o = frac - d, near = o - clamp(o, 0, 1), dot(near, near).
        const VF o0 = hn::Sub(hn::Set(df, lp.frac.x), hn::ConvertTo(df, d0));
        const VF o1 = hn::Sub(hn::Set(df, lp.frac.y), hn::ConvertTo(df, d1));
        const VF o2 = hn::Sub(hn::Set(df, lp.frac.z), hn::ConvertTo(df, d2));
        const VF n0 = hn::Sub(o0, hn::Min(hn::Max(o0, zero), one));
        const VF n1 = hn::Sub(o1, hn::Min(hn::Max(o1, zero), one));
        const VF n2 = hn::Sub(o2, hn::Min(hn::Max(o2, zero), one));
        const KeptLanes kept(
            hn::And(hn::FirstN(df, kNearCellCount - i), hn::Lt(SquaredLength(n0, n1, n2), limit)));
        n += AppendCells(kept, lp, d0, d1, d2, o0, o1, o2, cx + n, cy + n, cz + n, ox + n, oy + n,
                         oz + n);
    }
    return n;
}

// The 4 x 4 x 4 box of cell offsets (d0 fastest), the largest box SupportCells tests in lanes.
inline constexpr int kBoxSide = 4;
inline constexpr std::size_t kBoxCellCount = kBoxSide * kBoxSide * kBoxSide;
static_assert(kBoxCellCount <= kCellBatch);
struct BoxCellOffsets {
    alignas(64) std::int32_t d[3][kBoxCellCount];
};

constexpr BoxCellOffsets makeBoxCellOffsets() {
    BoxCellOffsets t{};
    for (std::size_t c = 0; c < kBoxCellCount; ++c) {
        t.d[0][c] = static_cast<std::int32_t>(c % kBoxSide);
        t.d[1][c] = static_cast<std::int32_t>(c / kBoxSide % kBoxSide);
        t.d[2][c] = static_cast<std::int32_t>(c / (kBoxSide * kBoxSide));
    }
    return t;
}

inline constexpr BoxCellOffsets kBoxCellOffsets = makeBoxCellOffsets();

// forEachSupportCell3D's cells for a support whose box of cells is at most 4 on each side (every
// small footprint), tested in lanes instead of walked column by column: the box, the ball and
// the three slabs, the same conservative tests in float (their margins are far above float's
// rounding, and an extra cell only costs its impulses' cut, which decides what is kept). Packs
// cells and offsets as NearCells does and returns their number, or -1 when the box is larger
// (the caller walks it). The walk's scalar double arithmetic was about a quarter of a filtered
// surface evaluation.
HWY_INLINE int SupportCells(const LatticePoint& lp, float r, const PlaneFootprint& fp,
                            std::int32_t* HWY_RESTRICT cx, std::int32_t* HWY_RESTRICT cy,
                            std::int32_t* HWY_RESTRICT cz, float* HWY_RESTRICT ox,
                            float* HWY_RESTRICT oy, float* HWY_RESTRICT oz) {
    int lo[3], side[3];
    for (int a = 0; a < 3; ++a) {
        const double e = fp.halfExtent[a] / r;
        const double f = lp.frac[a];
        if (!(e < kBoxSide)) return -1;
        lo[a] = static_cast<int>(std::floor(f - e));
        side[a] = static_cast<int>(std::floor(f + e)) - lo[a] + 1;
        if (side[a] > kBoxSide) return -1;
    }
    const DF df;
    const DI di;
    const VF zero = hn::Zero(df);
    const VF rv = hn::Set(df, r), halfR = hn::Set(df, 0.5f * r);
    const VF ball2 = hn::Set(
        df, static_cast<float>(fp.radius * fp.radius * (1.0 + 1e-5) + 1e-6 * double(r) * r));
    VF axis[3][3], reach[3];
    for (int s = 0; s < 3; ++s) {
        const glm::dvec3 a = fp.axis[s];
        for (int c = 0; c < 3; ++c)
            axis[s][c] = hn::Set(df, static_cast<float>(a[c]));
        reach[s] = hn::Set(
            df, static_cast<float>(fp.reach[s] +
                                   0.5 * r * (std::abs(a.x) + std::abs(a.y) + std::abs(a.z)) +
                                   1e-6 * r));
    }
    const auto side0 = hn::Set(di, side[0]), side1 = hn::Set(di, side[1]),
               side2 = hn::Set(di, side[2]);
    const auto lo0 = hn::Set(di, lo[0]), lo1 = hn::Set(di, lo[1]), lo2 = hn::Set(di, lo[2]);
    const VF f0 = hn::Set(df, lp.frac.x), f1 = hn::Set(df, lp.frac.y), f2 = hn::Set(df, lp.frac.z);
    // The cell's extent along one axis relative to the point: [low, low + r]; its distance to 0.
    auto gap = [&](VF low) { return hn::Max(low, hn::Max(zero, hn::Neg(hn::Add(low, rv)))); };
    std::size_t n = 0;
    for (std::size_t i = 0; i < kBoxCellCount; i += hn::Lanes(df)) {
        const auto b0 = hn::Load(di, kBoxCellOffsets.d[0] + i);
        const auto b1 = hn::Load(di, kBoxCellOffsets.d[1] + i);
        const auto b2 = hn::Load(di, kBoxCellOffsets.d[2] + i);
        const auto inBox =
            hn::And(hn::And(hn::Lt(b0, side0), hn::Lt(b1, side1)), hn::Lt(b2, side2));
        const auto d0 = hn::Add(b0, lo0), d1 = hn::Add(b1, lo1), d2 = hn::Add(b2, lo2);
        // As forEachSupportCell3D: the point's offset from the cell's corner, in cells.
        const VF o0 = hn::Sub(f0, hn::ConvertTo(df, d0));
        const VF o1 = hn::Sub(f1, hn::ConvertTo(df, d1));
        const VF o2 = hn::Sub(f2, hn::ConvertTo(df, d2));
        const VF low0 = hn::Neg(hn::Mul(o0, rv)), low1 = hn::Neg(hn::Mul(o1, rv)),
                 low2 = hn::Neg(hn::Mul(o2, rv));
        const VF g0 = gap(low0), g1 = gap(low1), g2 = gap(low2);
        auto keep = hn::And(hn::RebindMask(df, inBox),
                            hn::Le(hn::MulAdd(g0, g0, hn::MulAdd(g1, g1, hn::Mul(g2, g2))), ball2));
        const VF c0 = hn::Add(low0, halfR), c1 = hn::Add(low1, halfR), c2 = hn::Add(low2, halfR);
        for (int s = 0; s < 3; ++s) {
            const VF along =
                hn::MulAdd(c0, axis[s][0], hn::MulAdd(c1, axis[s][1], hn::Mul(c2, axis[s][2])));
            keep = hn::And(keep, hn::Le(hn::Abs(along), reach[s]));
        }
        const KeptLanes kept(keep);
        n += AppendCells(kept, lp, d0, d1, d2, o0, o1, o2, cx + n, cy + n, cz + n, ox + n, oy + n,
                         oz + n);
    }
    return static_cast<int>(n);
}

// The job's cells (the near cells, or the filtered support's) in batches of up to kCellBatch:
// each batch's seeds, Poisson counts and gathered impulses (tails zeroed to whole vectors) go to
// onBatch(g, batch), which reads s.counts for the batch's impulse counts. The value's and the
// gradient's sums share it, so both see the same impulses.
template <ImpulseOrientation kO, bool kMag, class OnBatch>
HWY_INLINE void ForEachImpulseBatch(const Lattice3D& l, const Job3D& job, Scratch3D& s,
                                    OnBatch&& onBatch) {
    const bool filtered =
        job.kind == Job3DKind::SurfaceFiltered || job.kind == Job3DKind::SlicedFiltered;
    const std::size_t batchSlots = kCellBatch + kMaxLanes;
    std::int32_t* cx = s.cx.ensure(batchSlots);
    std::int32_t* cy = s.cy.ensure(batchSlots);
    std::int32_t* cz = s.cz.ensure(batchSlots);
    float* ox = s.ox.ensure(batchSlots);
    float* oy = s.oy.ensure(batchSlots);
    float* oz = s.oz.ensure(batchSlots);
    s.counts.ensure(batchSlots);
    s.seeds.ensure(batchSlots);
    s.states.ensure(batchSlots);
    const std::size_t capacity = kCellBatch * static_cast<std::size_t>(l.cap) +
                                 2 * NeighbourhoodImpulses::kImpulseBlock + 2 * kMaxLanes;
    Gathered g = Buffers(s, capacity);

    NoiseConstants poisson;  // what PoissonCounts reads
    poisson.expMinusMean = l.expMinusMean;
    poisson.cap = l.cap;

    std::size_t batch = 0;
    auto flush = [&] {
        if (batch == 0) return;
        for (std::size_t i = batch; i < batch + kMaxLanes; ++i)
            cx[i] = cy[i] = cz[i] = 0;
        CellSeeds3D(l, cx, cy, cz, batch, s.seeds.data());
        PoissonCounts(poisson, s.seeds.data(), batch, s.counts.data(), s.states.data());
        g.count = 0;
        if (filtered) {
            GatherBatch<kO, kMag, true>(l, job, s, batch, g);
        } else {
            GatherBatch<kO, kMag, false>(l, job, s, batch, g);
        }
        g.padded = (g.count + kMaxLanes - 1) / kMaxLanes * kMaxLanes;
        // The padding's offsets are zeroed (their weights are by DrawsOf), so that no lane of a
        // sum can hold a NaN or an infinity.
        for (float* a : {g.a[0], g.a[1], g.a[2], g.a[3]}) {
            ZeroTail(a, g.count, g.padded);
        }
        ZeroTail(reinterpret_cast<float*>(g.state), g.count, g.padded);
        onBatch(static_cast<const Gathered&>(g), batch);
        batch = 0;
    };
    auto add = [&](glm::ivec3 cell, glm::vec3 o) {
        cx[batch] = cell.x;
        cy[batch] = cell.y;
        cz[batch] = cell.z;
        ox[batch] = o.x;
        oy[batch] = o.y;
        oz[batch] = o.z;
        if (++batch == kCellBatch) flush();
    };
    if (filtered) {
        const int boxed =
            SupportCells(locate(job.p, l.r), l.r, *job.footprint, cx, cy, cz, ox, oy, oz);
        if (boxed >= 0) {
            batch = static_cast<std::size_t>(boxed);
        } else {
            forEachSupportCell3D(job.p, l.r, *job.footprint, add);
        }
    } else {
        static_assert(kNearCellCount <= kCellBatch);
        batch = NearCells(locate(job.p, l.r), cx, cy, cz, ox, oy, oz);
    }
    flush();
}

template <ImpulseOrientation kO, bool kMag>
HWY_INLINE float EvaluateT(const Lattice3D& l, const Job3D& job, Scratch3D& s, FilterStats* stats) {
    float sum = 0.0f;
    std::size_t cells = 0, impulses = 0, kept = 0;
    ForEachImpulseBatch<kO, kMag>(l, job, s, [&](const Gathered& g, std::size_t batch) {
        for (std::size_t i = 0; i < batch; ++i) {
            impulses += static_cast<std::size_t>(s.counts.data()[i]);
        }
        cells += batch;
        switch (job.kind) {
            case Job3DKind::SurfaceUnfiltered:
                sum += SumKernels<Job3DKind::SurfaceUnfiltered, kO, kMag>(l, job, g, kept);
                break;
            case Job3DKind::SurfaceFiltered:
                sum += SumKernels<Job3DKind::SurfaceFiltered, kO, kMag>(l, job, g, kept);
                break;
            case Job3DKind::SolidUnfiltered:
                sum += SumKernels<Job3DKind::SolidUnfiltered, kO, kMag>(l, job, g, kept);
                break;
            case Job3DKind::SlicedFiltered:
                sum += SumKernels<Job3DKind::SlicedFiltered, kO, kMag>(l, job, g, kept);
                break;
        }
    });
    if (stats) {
        stats->cells = static_cast<int>(cells);
        stats->impulses = static_cast<int>(impulses);
        stats->kernels = static_cast<int>(kept);
    }
    const bool filtered =
        job.kind == Job3DKind::SurfaceFiltered || job.kind == Job3DKind::SlicedFiltered;
    return (filtered ? job.footprint->c.amplitude : job.K) * sum;
}

HWY_INLINE float Evaluate3DImpl(const Lattice3D& l, const Job3D& job, Scratch3D& s,
                                FilterStats* stats) {
    switch (l.orientation) {
        case ImpulseOrientation::Fixed:
            return l.drawsMagnitude ? EvaluateT<ImpulseOrientation::Fixed, true>(l, job, s, stats)
                                    : EvaluateT<ImpulseOrientation::Fixed, false>(l, job, s, stats);
        case ImpulseOrientation::Sphere:
            return l.drawsMagnitude
                       ? EvaluateT<ImpulseOrientation::Sphere, true>(l, job, s, stats)
                       : EvaluateT<ImpulseOrientation::Sphere, false>(l, job, s, stats);
        case ImpulseOrientation::PlaneAngle:
            return l.drawsMagnitude
                       ? EvaluateT<ImpulseOrientation::PlaneAngle, true>(l, job, s, stats)
                       : EvaluateT<ImpulseOrientation::PlaneAngle, false>(l, job, s, stats);
    }
    return 0.0f;
}

}  // namespace gabor::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // GABOR_SURFACE_SIMD_INL_H_
