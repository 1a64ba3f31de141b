// SIMD path of surface and sliced noise with their tangent-plane gradients (Highway, dynamic
// dispatch): the cells, streams and first cuts of the value's fast path (surface_simd-inl.h's
// NearCells, forEachSupportCell3D and GatherBatch, so the same impulses), and sums that add each
// kernel's derivative in the job's frame beside its value.

// As in surface_fast.cpp: no implicit contraction, so the cuts decide as the scalar references.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=off")
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "surface_gradient_fast.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "surface_gradient_simd.h"
#include "surface_simd-inl.h"

HWY_BEFORE_NAMESPACE();
namespace gabor::detail::HWY_NAMESPACE {

// Value and in-frame gradient (gt, gb) sums of a batch, K-free (or K'-free for filtered jobs).
struct GradientSums3 {
    float value = 0.0f, gt = 0.0f, gb = 0.0f;
};

template <Job3DKind kKind, ImpulseOrientation kO, bool kMag>
HWY_INLINE GradientSums3 SumGradients(const Lattice3D& l, const Job3D& job, const Gathered& g) {
    const DF df;
    const std::size_t lanes = hn::Lanes(df);
    const VF tx = hn::Set(df, job.t.x), ty = hn::Set(df, job.t.y), tz = hn::Set(df, job.t.z);
    const VF bx = hn::Set(df, job.b.x), by = hn::Set(df, job.b.y), bz = hn::Set(df, job.b.z);
    const VF nx = hn::Set(df, job.n.x), ny = hn::Set(df, job.n.y), nz = hn::Set(df, job.n.z);
    const VF quarter = hn::Set(df, 0.25f);
    const VF minusTwoPi = hn::Set(df, -kTwoPiF);
    constexpr bool kFiltered =
        kKind == Job3DKind::SurfaceFiltered || kKind == Job3DKind::SlicedFiltered;
    const FootprintFilter::Coefficients* c = kFiltered ? &job.footprint->c : nullptr;
    VF v = hn::Zero(df), gt = hn::Zero(df), gb = hn::Zero(df);
    for (std::size_t i = 0; i < g.padded; i += lanes) {
        const VF a0 = hn::Load(df, g.a[0] + i), a1 = hn::Load(df, g.a[1] + i);
        const VF a2 = hn::Load(df, g.a[2] + i);
        const MF valid = hn::FirstN(df, i < g.count ? g.count - i : 0);
        const Draws3D d = DrawsOf<kO, kMag>(l, hn::Load(DU(), g.state + i), valid);
        const VF mag = kMag ? d.magnitude : hn::Set(df, job.magnitude);
        if constexpr (!kFiltered) {
            // (a0, a1, a2) = d. The gradient in the frame: d's and F's (t, b) components.
            const VF d2 = SquaredLength(a0, a1, a2);
            const VF env = ExpNonPositive(hn::Mul(hn::Set(df, -job.piA2), d2));
            const VF dt = hn::Add(hn::Add(hn::Mul(a0, tx), hn::Mul(a1, ty)), hn::Mul(a2, tz));
            const VF db = hn::Add(hn::Add(hn::Mul(a0, bx), hn::Mul(a1, by)), hn::Mul(a2, bz));
            VF amp, turns, fx, fy;
            MF ok = hn::Eq(d.weight, d.weight);
            if constexpr (kKind == Job3DKind::SolidUnfiltered) {
                const Dir3 u = SolidDir<kO>(job, d.o0, d.o1);
                turns = hn::Mul(mag, Dot(u, a0, a1, a2));
                fx = hn::Mul(mag, Dot(u, tx, ty, tz));
                fy = hn::Mul(mag, Dot(u, bx, by, bz));
                amp = d.weight;
            } else if constexpr (kO == ImpulseOrientation::Sphere) {
                // The value frame-free, as the value's path; F's frame components beside it.
                const Dir3 u = SphereDir(d.o0, d.o1);
                const VF vn = Dot(u, nx, ny, nz);
                const VF s2 = hn::Sub(Dot(u, u.x, u.y, u.z), hn::Mul(vn, vn));
                const VF sv = hn::Sqrt(hn::Max(s2, hn::Set(df, 1e-30f)));
                const VF dn = hn::Add(hn::Add(hn::Mul(a0, nx), hn::Mul(a1, ny)), hn::Mul(a2, nz));
                const VF along = hn::Sub(Dot(u, a0, a1, a2), hn::Mul(vn, dn));
                const VF scale = hn::Div(mag, sv);
                turns = hn::Mul(scale, along);
                fx = hn::Mul(scale, Dot(u, tx, ty, tz));
                fy = hn::Mul(scale, Dot(u, bx, by, bz));
                ok = hn::Gt(s2, hn::Zero(df));
                amp = hn::Mul(d.weight, sv);
            } else {
                SurfaceFrequency<kO>(job, d.weight, mag, d.o0, d.o1, fx, fy, amp, ok);
                turns = hn::MulAdd(fx, dt, hn::Mul(fy, db));
            }
            const VF we = hn::IfThenElseZero(ok, hn::Mul(amp, env));
            const VF cs = CosTurns(turns);
            VF sn = CosTurns(hn::Sub(turns, quarter));
            const VF minusTwoPiA2 = hn::Set(df, -2.0f * job.piA2);
            // As the scalar references: the envelope's radial factor and the window W = m^2.
            VF radial = minusTwoPiA2, window = hn::Set(df, 1.0f);
            if (l.smooth) {
                const VF m = WindowComplement(hn::Mul(d2, hn::Set(df, l.invR2)));
                window = hn::Mul(m, m);
                radial = hn::Mul(m, hn::MulSub(m, minusTwoPiA2, hn::Set(df, 4.0f * l.invR2)));
                sn = hn::Mul(window, sn);
            }
            v = hn::MulAdd(hn::Mul(we, window), cs, v);
            gt = hn::MulAdd(
                we, hn::MulAdd(hn::Mul(radial, dt), cs, hn::Mul(hn::Mul(minusTwoPi, fx), sn)), gt);
            gb = hn::MulAdd(
                we, hn::MulAdd(hn::Mul(radial, db), cs, hn::Mul(hn::Mul(minusTwoPi, fy), sn)), gb);
        } else {
            // (a0, a1, a2, a3) = (x, y, h, u), as the value's filtered sum.
            const VF a3 = hn::Load(df, g.a[3] + i);
            VF fx, fy, amp, extraPhase = hn::Zero(df);
            MF ok;
            if constexpr (kKind == Job3DKind::SurfaceFiltered) {
                SurfaceFrequency<kO>(job, d.weight, mag, d.o0, d.o1, fx, fy, amp, ok);
            } else {
                const Dir3 u = SolidDir<kO>(job, d.o0, d.o1);
                const Dir3 F{hn::Mul(mag, u.x), hn::Mul(mag, u.y), hn::Mul(mag, u.z)};
                fx = Dot(F, tx, ty, tz);
                fy = Dot(F, bx, by, bz);
                extraPhase = hn::Mul(hn::Mul(hn::Set(df, kTwoPiF), Dot(F, nx, ny, nz)), a2);
                amp = d.weight;
                ok = hn::Eq(d.weight, d.weight);
            }
            const VF e = hn::Add(hn::Add(hn::Mul(hn::Mul(hn::Set(df, c->mxx), fx), fx),
                                         hn::Mul(hn::Mul(hn::Set(df, 2.0f * c->mxy), fx), fy)),
                                 hn::Mul(hn::Mul(hn::Set(df, c->myy), fy), fy));
            const VF t = hn::Add(a3, e);
            const MF keep = hn::And(hn::And(ok, hn::Lt(t, hn::Set(df, c->cutAbsolute))), valid);
            const VF gxx = hn::Set(df, c->gxx), gxy = hn::Set(df, c->gxy);
            const VF gyy = hn::Set(df, c->gyy);
            const VF px = hn::Add(hn::Mul(gxx, fx), hn::Mul(gxy, fy));
            const VF py = hn::Add(hn::Mul(gxy, fx), hn::Mul(gyy, fy));
            const VF phase = hn::Add(hn::Add(hn::Mul(px, a0), hn::Mul(py, a1)), extraPhase);
            const VF we = hn::IfThenElseZero(
                keep, hn::Mul(amp, ExpNonPositive(hn::Neg(hn::Min(t, hn::Set(df, 80.0f))))));
            const VF turns = hn::Mul(phase, hn::Set(df, 0.159154943091895336f));
            const VF cs = CosTurns(turns);
            VF sn = CosTurns(hn::Sub(turns, quarter));
            const VF qxx = hn::Set(df, c->qxx), qxy = hn::Set(df, c->qxy);
            const VF qyy = hn::Set(df, c->qyy), minusTwo = hn::Set(df, -2.0f);
            const VF qx = hn::MulAdd(qxx, a0, hn::Mul(qxy, a1));
            const VF qy = hn::MulAdd(qxy, a0, hn::Mul(qyy, a1));
            // The smooth window of u and its in-plane gradient, as the scalar reference.
            VF radial = minusTwo, window = hn::Set(df, 1.0f);
            if (c->window > 0.0f) {
                const VF m = WindowComplement(hn::Mul(a3, hn::Set(df, c->window)));
                window = hn::Mul(m, m);
                radial = hn::Mul(hn::Mul(minusTwo, m), hn::Add(m, hn::Set(df, 2.0f * c->window)));
                sn = hn::Mul(window, sn);
            }
            v = hn::MulAdd(hn::Mul(we, window), cs, v);
            gt = hn::MulAdd(we, hn::MulSub(hn::Mul(radial, qx), cs, hn::Mul(px, sn)), gt);
            gb = hn::MulAdd(we, hn::MulSub(hn::Mul(radial, qy), cs, hn::Mul(py, sn)), gb);
        }
    }
    GradientSums3 s;
    s.value = hn::GetLane(hn::SumOfLanes(df, v));
    s.gt = hn::GetLane(hn::SumOfLanes(df, gt));
    s.gb = hn::GetLane(hn::SumOfLanes(df, gb));
    return s;
}

// EvaluateT (surface_simd-inl.h) with the gradient sums: the same cells in the same batches.
template <ImpulseOrientation kO, bool kMag>
HWY_INLINE ValueGradient3 EvaluateGradientT(const Lattice3D& l, const Job3D& job, Scratch3D& s) {
    GradientSums3 total;
    ForEachImpulseBatch<kO, kMag>(l, job, s, [&](const Gathered& g, std::size_t) {
        GradientSums3 part;
        switch (job.kind) {
            case Job3DKind::SurfaceUnfiltered:
                part = SumGradients<Job3DKind::SurfaceUnfiltered, kO, kMag>(l, job, g);
                break;
            case Job3DKind::SurfaceFiltered:
                part = SumGradients<Job3DKind::SurfaceFiltered, kO, kMag>(l, job, g);
                break;
            case Job3DKind::SolidUnfiltered:
                part = SumGradients<Job3DKind::SolidUnfiltered, kO, kMag>(l, job, g);
                break;
            case Job3DKind::SlicedFiltered:
                part = SumGradients<Job3DKind::SlicedFiltered, kO, kMag>(l, job, g);
                break;
        }
        total.value += part.value;
        total.gt += part.gt;
        total.gb += part.gb;
    });
    const bool filtered =
        job.kind == Job3DKind::SurfaceFiltered || job.kind == Job3DKind::SlicedFiltered;
    const float scale = filtered ? job.footprint->c.amplitude : job.K;
    return {scale * total.value, scale * (total.gt * job.t + total.gb * job.b)};
}

ValueGradient3 Evaluate3DGradient(const Lattice3D& l, const Job3D& job) {
    thread_local Scratch3D scratch;
    switch (l.orientation) {
        case ImpulseOrientation::Fixed:
            return l.drawsMagnitude
                       ? EvaluateGradientT<ImpulseOrientation::Fixed, true>(l, job, scratch)
                       : EvaluateGradientT<ImpulseOrientation::Fixed, false>(l, job, scratch);
        case ImpulseOrientation::Sphere:
            return l.drawsMagnitude
                       ? EvaluateGradientT<ImpulseOrientation::Sphere, true>(l, job, scratch)
                       : EvaluateGradientT<ImpulseOrientation::Sphere, false>(l, job, scratch);
        case ImpulseOrientation::PlaneAngle:
            return l.drawsMagnitude
                       ? EvaluateGradientT<ImpulseOrientation::PlaneAngle, true>(l, job, scratch)
                       : EvaluateGradientT<ImpulseOrientation::PlaneAngle, false>(l, job, scratch);
    }
    return {};
}

}  // namespace gabor::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace gabor::detail {

HWY_EXPORT(Evaluate3DGradient);

ValueGradient3 evaluate3DGradient(const Lattice3D& lattice, const Job3D& job) {
    return HWY_DYNAMIC_DISPATCH(Evaluate3DGradient)(lattice, job);
}

}  // namespace gabor::detail

#endif  // HWY_ONCE
