// Sliced solid noise (Lagae & Drettakis 2011): each 3D kernel restricted to the tangent plane is
// a 2D Gabor kernel with a weight and a phase, K exp(-pi a^2 h^2) exp(-pi a^2 |d_t|^2)
// cos(2 pi F_t . d_t + 2 pi F_n h), filtered in that plane by the footprint. Convolving
// cos(2 pi F.x + phi) times a Gaussian envelope with a Gaussian gives the filtered kernel of the
// phase-free case with the same phi, so the 2D filter's coefficients serve unchanged.
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "gabor/solid_noise.h"
#include "solid_internal.h"
#include "surface_simd.h"

namespace gabor {

float SolidNoise::evaluateSliced(const SurfacePoint& s, glm::vec3 dpdx, glm::vec3 dpdy,
                                 const FilterOptions& options, FilterStats* stats) const {
    const detail::PlaneFrame f = detail::planeFrame(s, false);
    const glm::dmat2 M = f.valid ? detail::planeJacobian(f, dpdx, dpdy) : glm::dmat2(0.0);
    return slicedInFrame(s.p, f, M, options, stats, false);
}

float SolidNoise::evaluateSlicedScalar(const SurfacePoint& s, glm::vec3 dpdx, glm::vec3 dpdy,
                                       const FilterOptions& options, FilterStats* stats) const {
    const detail::PlaneFrame f = detail::planeFrame(s, false);
    const glm::dmat2 M = f.valid ? detail::planeJacobian(f, dpdx, dpdy) : glm::dmat2(0.0);
    return slicedInFrame(s.p, f, M, options, stats, true);
}

float SolidNoise::evaluateSliced(const SurfacePoint& s, const TangentFrame& frame,
                                 const glm::mat2& M, const FilterOptions& options,
                                 FilterStats* stats) const {
    const detail::PlaneFrame f = detail::planeFrame(s, false);
    const glm::dmat2 Mf = f.valid ? detail::planeJacobian(f, frame, M) : glm::dmat2(0.0);
    return slicedInFrame(s.p, f, Mf, options, stats, false);
}

float SolidNoise::slicedInFrame(glm::vec3 p, const detail::PlaneFrame& f, const glm::dmat2& M,
                                const FilterOptions& options, FilterStats* stats,
                                bool scalar) const {
    if (stats) *stats = FilterStats{0, 0, 0, FootprintFilter::Mode::Mean};
    const float r = lattice_.r;
    if (!f.valid || !detail::usablePoint3(p, r)) return 0.0f;
    const detail::PlaneFootprint fp = detail::planeFootprint(plane_, f, M, options);
    if (stats) stats->mode = fp.mode;
    if (fp.mode == FootprintFilter::Mode::Mean) return 0.0f;
    if (fp.mode == FootprintFilter::Mode::Unfiltered) {
        return scalar ? evaluateScalar(p) : evaluate(p);
    }
    if (!scalar) {
        detail::Job3D job;
        job.kind = detail::Job3DKind::SlicedFiltered;
        job.p = p;
        job.t = f.t;
        job.b = f.b;
        job.n = f.n;
        job.magnitude = lattice_.magnitude;
        job.direction = direction_;
        job.footprint = &fp;
        return detail::evaluate3D(lattice_, job, stats);
    }

    const FootprintFilter::Coefficients& c = fp.c;
    const bool fixed = lattice_.orientation == ImpulseOrientation::Fixed;
    int cells = 0, impulses = 0, kernels = 0;
    float sum = 0.0f;
    detail::forEachSupportCell3D(p, r, fp, [&](glm::ivec3 cell, glm::vec3 o) {
        int count = 0;
        Lcg rng = detail::cellStream(lattice_, cell, count);
        ++cells;
        impulses += count;
        for (int i = 0; i < count; ++i) {
            const detail::RawImpulse imp = detail::drawImpulse(lattice_, rng);
            const glm::vec3 d = (o - glm::vec3(imp.u, imp.v, imp.w)) * r;
            const float x = glm::dot(d, f.t), y = glm::dot(d, f.b), h = glm::dot(d, f.n);
            const float u = c.qxx * x * x + 2.0f * c.qxy * x * y + c.qyy * y * y + fp.piA2 * h * h;
            if (u >= c.cutRelative) continue;
            const glm::vec3 F =
                imp.magnitude * (fixed ? direction_ : detail::sphereDirection(imp.o0, imp.o1));
            const float fx = glm::dot(F, f.t), fy = glm::dot(F, f.b), fn = glm::dot(F, f.n);
            const float t = u + c.mxx * fx * fx + 2.0f * c.mxy * fx * fy + c.myy * fy * fy;
            if (t >= c.cutAbsolute) continue;
            const float px = c.gxx * fx + c.gxy * fy, py = c.gxy * fx + c.gyy * fy;
            const float phase = px * x + py * y + detail::kTwoPiF * fn * h;
            sum += imp.weight * std::exp(-t) * std::cos(phase);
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

}  // namespace gabor
