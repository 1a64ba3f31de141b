// Internal to noise/: the filtered evaluation in the tangent plane that surface noise and sliced
// solid noise share (set-up, early exits, the scalar reference sum and the FilterStats it fills);
// each supplies only how one impulse becomes an in-plane kernel.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat2x2.hpp>
#include <glm/vec3.hpp>

#include "gabor/filter.h"
#include "gabor/noise.h"
#include "solid_internal.h"

namespace gabor::detail {

// One impulse as a kernel in the plane frame: its tangential frequency (fx, fy), the factor on
// its envelope and cosine, and a phase added to 2 pi F_t . d_t (sliced noise's 2 pi F_n h).
struct PlaneKernel {
    float amplitude = 0.0f, fx = 0.0f, fy = 0.0f, phase = 0.0f;
};

// A surface noise impulse as a kernel of the plane frame f: a sphere-oriented impulse's
// frequency projected onto the plane (its amplitude times the projection's length, false when
// the projection vanishes), a plane-angle one's in the plane, a fixed one's (fx0, fy0), the
// lattice's fixed frequency, which the caller computes once.
inline bool surfacePlaneKernel(const Lattice3D& l, const PlaneFrame& f, const RawImpulse& imp,
                               float fx0, float fy0, PlaneKernel& k) {
    k.amplitude = imp.weight;
    k.fx = fx0;
    k.fy = fy0;
    if (l.orientation == ImpulseOrientation::Sphere) {
        const glm::vec3 v = sphereDirection(imp.o0, imp.o1);
        const float vx = glm::dot(v, f.t), vy = glm::dot(v, f.b);
        const float s2 = vx * vx + vy * vy;
        if (!(s2 > 0.0f)) return false;
        const float sv = std::sqrt(s2);
        k.amplitude *= sv;
        k.fx = imp.magnitude * vx / sv;
        k.fy = imp.magnitude * vy / sv;
    } else if (l.orientation == ImpulseOrientation::PlaneAngle) {
        k.fx = imp.magnitude * std::cos(imp.o0);
        k.fy = imp.magnitude * std::sin(imp.o0);
    }
    return true;
}

// The scalar reference of a filtered sum: every impulse of the support cells, cut first by its
// envelope exponent u (which needs no frequency), then by the filtered exponent t. kernel(imp, h,
// k) fills k for impulse imp at distance h from the plane, or returns false when the impulse
// contributes nothing. Fills the counts of stats (when given).
template <class KernelFn>
float filteredPlaneSum(const Lattice3D& lattice, glm::vec3 p, const PlaneFrame& f,
                       const PlaneFootprint& fp, FilterStats* stats, KernelFn&& kernel) {
    const FootprintFilter::Coefficients& c = fp.c;
    const float r = lattice.r;
    int cells = 0, impulses = 0, kernels = 0;
    float sum = 0.0f;
    forEachSupportCell3D(p, r, fp, [&](glm::ivec3 cell, glm::vec3 o) {
        int count = 0;
        Lcg rng = cellStream(lattice, cell, count);
        ++cells;
        impulses += count;
        for (int i = 0; i < count; ++i) {
            const RawImpulse imp = drawImpulse(lattice, rng);
            const glm::vec3 d = (o - glm::vec3(imp.u, imp.v, imp.w)) * r;
            const float x = glm::dot(d, f.t), y = glm::dot(d, f.b), h = glm::dot(d, f.n);
            const float u = c.qxx * x * x + 2.0f * c.qxy * x * y + c.qyy * y * y + fp.piA2 * h * h;
            if (u >= c.cutRelative) continue;
            PlaneKernel k;
            if (!kernel(imp, h, k)) continue;
            const float fx = k.fx, fy = k.fy;
            const float t = u + c.mxx * fx * fx + 2.0f * c.mxy * fx * fy + c.myy * fy * fy;
            if (t >= c.cutAbsolute) continue;
            const float px = c.gxx * fx + c.gxy * fy, py = c.gxy * fx + c.gyy * fy;
            float window = 1.0f;  // the smooth window of u (window.h)
            if (c.window > 0.0f) {
                const float m = std::max(1.0f - u * c.window, 0.0f);
                window = m * m;
            }
            sum += k.amplitude * std::exp(-t) * window * std::cos(px * x + py * y + k.phase);
            ++kernels;
        }
    });
    if (stats) {
        stats->cells = cells;
        stats->impulses = impulses;
        stats->kernels = kernels;
    }
    return c.amplitude * sum;
}

// A filtered evaluation at p in frame f with tangent-plane Jacobian M: the mean where the input
// is unusable or the footprint fades every kernel, unfiltered() where it is too small to matter,
// else fast(footprint) or, when `scalar`, the reference sum with `kernel` as above.
template <class UnfilteredFn, class FastFn, class KernelFn>
float filteredInPlane(const Lattice3D& lattice, const GaborNoise& plane, glm::vec3 p,
                      const PlaneFrame& f, const glm::dmat2& M, const FilterOptions& options,
                      FilterStats* stats, bool scalar, UnfilteredFn&& unfiltered, FastFn&& fast,
                      KernelFn&& kernel) {
    if (stats) *stats = FilterStats{0, 0, 0, FootprintFilter::Mode::Mean};
    if (!f.valid || !usablePoint3(p, lattice.r)) return 0.0f;
    const PlaneFootprint fp = planeFootprint(plane, f, M, options);
    if (stats) stats->mode = fp.mode;
    if (fp.mode == FootprintFilter::Mode::Mean) return 0.0f;
    if (fp.mode == FootprintFilter::Mode::Unfiltered) return unfiltered();
    if (!scalar) return fast(fp);
    return filteredPlaneSum(lattice, p, f, fp, stats, kernel);
}

}  // namespace gabor::detail
