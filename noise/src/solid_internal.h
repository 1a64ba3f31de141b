// Internal to noise/: what the surface, sliced and solid evaluators share. The impulse draws of
// the 3D lattice (one definition, so cellImpulses() and every evaluator read the same streams),
// the per-point frame and footprint set-up in the tangent plane, and the walk over the cells
// that the filtered kernels' support ellipsoid meets.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat2x2.hpp>
#include <glm/vec3.hpp>

#include "gabor/filter.h"
#include "gabor/noise.h"
#include "gabor/random.h"
#include "gabor/solid_noise.h"
#include "gabor/surface_geometry.h"

namespace gabor::detail {

inline constexpr float kTwoPiF = 2.0f * std::numbers::pi_v<float>;

// One impulse's draws, orientation unprocessed: (o0, o1) = (z, azimuth) for Sphere, o0 = the
// angle for PlaneAngle.
struct RawImpulse {
    float u, v, w, weight, magnitude, o0, o1;
};

inline Lcg cellStream(const Lattice3D& lattice, glm::ivec3 cell, int& count) {
    Lcg rng(cellSeed3D(cell.x, cell.y, cell.z, lattice.seed, lattice.seeding));
    count = rng.poisson(lattice.expMinusMean, lattice.cap);
    return rng;
}

// uniform(lo, hi) as Lcg computes it, with span = hi - lo computed once in float.
inline float uniformSpan(Lcg& rng, float lo, float span) {
    return lo + span * rng.uniform();
}

inline RawImpulse drawImpulse(const Lattice3D& lattice, Lcg& rng) {
    RawImpulse d;
    d.u = rng.uniform();
    d.v = rng.uniform();
    d.w = rng.uniform();
    d.weight = uniformSpan(rng, -1.0f, 2.0f);
    d.magnitude = lattice.drawsMagnitude
                      ? uniformSpan(rng, lattice.magnitudeLo, lattice.magnitudeSpan)
                      : lattice.magnitude;
    d.o0 = d.o1 = 0.0f;
    switch (lattice.orientation) {
        case ImpulseOrientation::Fixed:
            break;
        case ImpulseOrientation::Sphere:
            d.o0 = uniformSpan(rng, -1.0f, 2.0f);
            d.o1 = uniformSpan(rng, 0.0f, kTwoPiF);
            break;
        case ImpulseOrientation::PlaneAngle:
            d.o0 = uniformSpan(rng, lattice.angleLo, lattice.angleSpan);
            break;
    }
    return d;
}

// One cell's impulses into out; with Fixed orientation the direction arrays stay empty (the
// caller knows whether its one orientation is an angle or a 3D direction).
void drawCell(const Lattice3D& lattice, glm::ivec3 cell, CellImpulses3D& out);

// E[exp(-2 pi |F|^2 / a^2)] + 1 over the distribution of |F| (F0, or uniform in [F0Min, F0Max]).
double frequencyBracket(const GaborParams& params);

// The unit vector of a Sphere draw (z, azimuth).
inline glm::vec3 sphereDirection(float z, float azimuth) {
    const float rho = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return {rho * std::cos(azimuth), rho * std::sin(azimuth), z};
}

// Beyond 2^24 cells from the origin a float position has no fraction of a cell left.
inline bool usablePoint3(glm::vec3 p, float r) {
    const float limit = 0x1p24f * r;
    return std::abs(p.x) < limit && std::abs(p.y) < limit && std::abs(p.z) < limit;
}

// A point's cell and its position inside it (cell units), computed as the 2D evaluators do, so
// offsets keep their precision far from the origin.
struct LatticePoint {
    glm::ivec3 cell;
    glm::vec3 frac;
};
// p must be usable (usablePoint3), so p / r converts to int exactly.
inline LatticePoint locate(glm::vec3 p, float r) {
    const glm::vec3 pc = p / r;
    glm::ivec3 cell;
    for (int k = 0; k < 3; ++k) {
        const int i = static_cast<int>(pc[k]);  // floor without a library call
        cell[k] = i - (static_cast<float>(i) > pc[k] ? 1 : 0);
    }
    return {cell, pc - glm::vec3(cell)};
}

// Offsets of the 3 x 3 x 3 cells around a point that can hold an impulse within r of it: the
// nearest point of the cell is closer than r (with a margin for the rounding of offsets).
template <class CellFn>
void forEachNearCell(const LatticePoint& lp, CellFn&& fn) {
    for (int dk = -1; dk <= 1; ++dk) {
        for (int dj = -1; dj <= 1; ++dj) {
            for (int di = -1; di <= 1; ++di) {
                const glm::vec3 o = lp.frac - glm::vec3(di, dj, dk);  // point - cell corner
                const glm::vec3 near = o - glm::clamp(o, glm::vec3(0.0f), glm::vec3(1.0f));
                if (glm::dot(near, near) >= 1.0f + 1e-4f) continue;
                fn(lp.cell + glm::ivec3(di, dj, dk), o);
            }
        }
    }
}

// The smooth window (window.h) of an impulse at squared distance d2 < r^2, or 1 (truncated).
inline float windowOf(const Lattice3D& lattice, float d2) {
    if (!lattice.smooth) return 1.0f;
    const float m = std::max(1.0f - d2 * lattice.invR2, 0.0f);
    return m * m;
}

// The walk of the unfiltered scalar references: fn(imp, d, d2) for every impulse of the cells
// around p within r of it, d = p - x_i in noise units and d2 = |d|^2.
template <class ImpulseFn>
void forEachNearImpulse(const Lattice3D& lattice, glm::vec3 p, ImpulseFn&& fn) {
    const float r = lattice.r;
    const float r2 = r * r;
    forEachNearCell(locate(p, r), [&](glm::ivec3 cell, glm::vec3 o) {
        int count = 0;
        Lcg rng = cellStream(lattice, cell, count);
        for (int i = 0; i < count; ++i) {
            const RawImpulse imp = drawImpulse(lattice, rng);
            const glm::vec3 d = (o - glm::vec3(imp.u, imp.v, imp.w)) * r;
            const float d2 = d.x * d.x + d.y * d.y + d.z * d.z;
            if (d2 < r2) fn(imp, d, d2);
        }
    });
}

// The orthonormal frame (t, b, n) a surface evaluation works in, and the tangent-plane
// Jacobian in it. `valid` is false for input that gets the mean (zero or non-finite normal,
// non-finite position, a field direction that is missing or parallel to n where one is needed).
struct PlaneFrame {
    bool valid = false;
    glm::vec3 t{0.0f}, b{0.0f}, n{0.0f};
};

// From the normal alone (tangentFrame), or with t along the field's tangential part.
PlaneFrame planeFrame(const SurfacePoint& s, bool alongDirection);

// M in the frame from the screen derivatives: [dpdx.t dpdy.t ; dpdx.b dpdy.b], in double.
glm::dmat2 planeJacobian(const PlaneFrame& f, glm::vec3 dpdx, glm::vec3 dpdy);
// The caller's M (in its frame) re-expressed in f: C M with C the rotation between the frames.
glm::dmat2 planeJacobian(const PlaneFrame& f, const TangentFrame& caller, const glm::mat2& M);

// Everything of a filtered surface evaluation that depends on the footprint alone: the 2D
// filter's coefficients (FootprintFilter, in the plane frame), pi a^2 for the weight in h, and
// the support ellipsoid {pi a^2 h^2 + pi d_t^T Q d_t < S} that bounds the kept kernels, as its
// world bounding box, its three axes (n, e1, e2) with their semi-axes, and its largest semi-axis.
// A cell is visited only if it meets the box, the slab |x . axis| <= semi-axis of every axis, and
// the ball of the largest semi-axis: the slabs cut long thin ellipsoids down to their cells, the
// ball round ones.
struct PlaneFootprint {
    FootprintFilter::Mode mode = FootprintFilter::Mode::Mean;
    FootprintFilter::Coefficients c{};
    float piA2 = 0.0f;
    glm::dvec3 halfExtent{0.0};
    glm::dvec3 axis[3]{};
    double reach[3]{};
    double radius = 0.0;
};

PlaneFootprint planeFootprint(const GaborNoise& plane, const PlaneFrame& f, const glm::dmat2& M,
                              const FilterOptions& options);

// floor and ceil of a double already clamped to a small integer range: plain conversions, since
// without SSE4.1 std::floor and std::ceil are library calls, and the walk makes several per
// column of cells.
inline int floorSmall(double x) {
    const int i = static_cast<int>(x);
    return i - (static_cast<double>(i) > x ? 1 : 0);
}
inline int ceilSmall(double x) {
    const int i = static_cast<int>(x);
    return i + (static_cast<double>(i) < x ? 1 : 0);
}

// Calls fn(cell, o) for every cell that can hold an impulse of the support, o being the point's
// offset from the cell's corner in cell units. Columns run along the world axis closest to n, so
// that a flat ellipsoid costs its footprint in cells, not its bounding box.
template <class CellFn>
void forEachSupportCell3D(glm::vec3 p, float r, const PlaneFootprint& fp, CellFn&& fn) {
    const LatticePoint lp = locate(p, r);
    const glm::dvec3 frac(lp.frac);
    const double invR = 1.0 / r;
    // Column axis K: the world axis most aligned with the ellipsoid's short axis n.
    const glm::dvec3 n = fp.axis[0];
    int K = 2;
    if (std::abs(n.x) >= std::abs(n.y) && std::abs(n.x) >= std::abs(n.z)) {
        K = 0;
    } else if (std::abs(n.y) >= std::abs(n.z)) {
        K = 1;
    }
    const int I = (K + 1) % 3, J = (K + 2) % 3;
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        const double e = fp.halfExtent[a] * invR;
        lo[a] = static_cast<int>(std::floor(frac[a] - e));
        hi[a] = static_cast<int>(std::floor(frac[a] + e));
    }
    // A cell (a cube of side r) meets the slab |x . a| <= R iff its centre c has |c . a| <= R +
    // (r / 2) |a|_1, the cube's half-width along a.
    // Along the column the centre moves by r axis[K] per cell: slope[s], and its inverse
    // (none where the slab is parallel to the column).
    double reach[3], slope[3], invSlope[3];
    for (int s = 0; s < 3; ++s) {
        const glm::dvec3 a = fp.axis[s];
        reach[s] =
            fp.reach[s] + 0.5 * r * (std::abs(a.x) + std::abs(a.y) + std::abs(a.z)) + 1e-6 * r;
        slope[s] = r * a[K];
        invSlope[s] = std::abs(slope[s]) < 1e-12 * r ? 0.0 : 1.0 / slope[s];
    }
    const double ball2 = fp.radius * fp.radius * (1.0 + 1e-5) + 1e-6 * r * r;
    const double invR2 = 1.0 / r;
    // The slabs only pay for themselves when the ellipsoid is far from round.
    const bool slabs = fp.reach[2] < 0.7 * fp.radius;
    // Distance from 0 to the interval [low, low + r] (a cell's extent along one axis).
    auto gap = [r](double low) { return low > 0.0 ? low : std::max(0.0, -(low + r)); };
    for (int j = lo[J]; j <= hi[J]; ++j) {
        const double lowJ = (j - frac[J]) * r;
        const double gJ = gap(lowJ);
        if (gJ * gJ > ball2) continue;
        for (int i = lo[I]; i <= hi[I]; ++i) {
            const double lowI = (i - frac[I]) * r;
            const double gI = gap(lowI);
            const double columnGap2 = gI * gI + gJ * gJ;
            if (columnGap2 > ball2) continue;
            // Cells k of the column meeting the ball: [lowK + k r, lowK + (k + 1) r] within
            // `rest` of 0 along K.
            const double rest = std::sqrt(ball2 - columnGap2);
            const double lowK = -frac[K] * r;
            int kLo = std::max(lo[K], ceilSmall(std::clamp((-rest - lowK) * invR2 - 1.0,
                                                           lo[K] - 1.0, hi[K] + 1.0)));
            int kHi = std::min(
                hi[K], floorSmall(std::clamp((rest - lowK) * invR2, lo[K] - 1.0, hi[K] + 1.0)));
            if (slabs) {
                // Cell centre minus p, noise units, at k = 0; the k-th cell adds k r along K.
                glm::dvec3 c0(0.0);
                c0[I] = lowI + 0.5 * r;
                c0[J] = lowJ + 0.5 * r;
                c0[K] = lowK + 0.5 * r;
                for (int s = 0; s < 3 && kLo <= kHi; ++s) {
                    const double along = glm::dot(c0, fp.axis[s]);
                    if (invSlope[s] == 0.0) {
                        if (std::abs(along) > reach[s]) kHi = kLo - 1;
                        continue;
                    }
                    double k0 = (-reach[s] - along) * invSlope[s];
                    double k1 = (reach[s] - along) * invSlope[s];
                    if (k0 > k1) std::swap(k0, k1);
                    // Clamped into [kLo - 1, kHi + 1] first, so the conversions stay in range.
                    kLo = std::max(kLo, ceilSmall(std::clamp(k0, kLo - 1.0, kHi + 1.0)));
                    kHi = std::min(kHi, floorSmall(std::clamp(k1, kLo - 1.0, kHi + 1.0)));
                }
            }
            for (int k = kLo; k <= kHi; ++k) {
                glm::ivec3 d(0);
                d[I] = i;
                d[J] = j;
                d[K] = k;
                fn(lp.cell + d, lp.frac - glm::vec3(d));
            }
        }
    }
}

}  // namespace gabor::detail
