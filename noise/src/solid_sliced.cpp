// Sliced solid noise (Lagae & Drettakis 2011): each 3D kernel restricted to the tangent plane is
// a 2D Gabor kernel with a weight and a phase, K exp(-pi a^2 h^2) exp(-pi a^2 |d_t|^2)
// cos(2 pi F_t . d_t + 2 pi F_n h), filtered in that plane by the footprint. Convolving
// cos(2 pi F.x + phi) times a Gaussian envelope with a Gaussian gives the filtered kernel of the
// phase-free case with the same phi, so the 2D filter's coefficients serve unchanged.
#include <glm/geometric.hpp>

#include "gabor/solid_noise.h"
#include "solid_internal.h"
#include "surface_filtered.h"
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
    const bool fixed = lattice_.orientation == ImpulseOrientation::Fixed;
    return detail::filteredInPlane(
        lattice_, plane_, p, f, M, options, stats, scalar,
        [&] { return scalar ? evaluateScalar(p) : evaluate(p); },
        [&](const detail::PlaneFootprint& fp) {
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
        },
        [&](const detail::RawImpulse& imp, float h, detail::PlaneKernel& k) {
            const glm::vec3 F =
                imp.magnitude * (fixed ? direction_ : detail::sphereDirection(imp.o0, imp.o1));
            k.amplitude = imp.weight;
            k.fx = glm::dot(F, f.t);
            k.fy = glm::dot(F, f.b);
            k.phase = detail::kTwoPiF * glm::dot(F, f.n) * h;
            return true;
        });
}

}  // namespace gabor
