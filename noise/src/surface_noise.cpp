// Surface Gabor noise: construction, the scalar reference evaluation and filtered evaluation.
#include "gabor/surface_noise.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "solid_internal.h"
#include "surface_filtered.h"
#include "surface_simd.h"

namespace gabor {
namespace {

const GaborParams& checked(const GaborParams& p) {
    if (std::string error = validateParams(p); !error.empty()) throw std::invalid_argument(error);
    return p;
}

ImpulseOrientation surfaceOrientation(const GaborParams& p) {
    switch (p.type) {
        case NoiseType::Anisotropic:
            return ImpulseOrientation::Fixed;
        case NoiseType::Isotropic:
            return ImpulseOrientation::Sphere;
        case NoiseType::BandLimited:
            break;
    }
    // Over the whole circle an angle from the field is a uniform direction in the plane, which
    // the frame-free random vector gives without reading the field at all.
    const bool full = p.w0Max - p.w0Min >= 2.0 * std::numbers::pi * (1.0 - 1e-12);
    return full ? ImpulseOrientation::Sphere : ImpulseOrientation::PlaneAngle;
}

}  // namespace

SurfaceNoise::SurfaceNoise(const GaborParams& params)
    : params_(checked(params)),
      lattice_(detail::makeLattice(params, surfaceOrientation(params))),
      plane_(params) {}

void SurfaceNoise::cellImpulses(glm::ivec3 cell, CellImpulses3D& out) const {
    detail::drawCell(lattice_, cell, out);
    if (lattice_.orientation == ImpulseOrientation::Fixed) {
        out.angle.assign(out.count, lattice_.fixedAngle);
    }
}

float SurfaceNoise::evaluateScalar(const SurfacePoint& s) const {
    const detail::PlaneFrame f = detail::planeFrame(s, usesDirection());
    if (!f.valid || !detail::usablePoint3(s.p, lattice_.r)) return 0.0f;
    const auto piA2 = static_cast<float>(std::numbers::pi * params_.a * params_.a);
    const float fx0 = lattice_.magnitude * std::cos(lattice_.fixedAngle);
    const float fy0 = lattice_.magnitude * std::sin(lattice_.fixedAngle);
    const glm::vec3 n = f.n;
    float sum = 0.0f;
    detail::forEachNearImpulse(
        lattice_, s.p, [&](const detail::RawImpulse& imp, glm::vec3 d, float d2) {
            float amplitude = imp.weight, phase = 0.0f;
            switch (lattice_.orientation) {
                case ImpulseOrientation::Sphere: {
                    // Frame-free: v_t . d_t = v . d - (v . n)(d . n), |v_t|^2 = |v|^2 - (v . n)^2.
                    const glm::vec3 v = detail::sphereDirection(imp.o0, imp.o1);
                    const float vn = glm::dot(v, n);
                    const float s2 = glm::dot(v, v) - vn * vn;
                    if (!(s2 > 0.0f)) return;
                    const float sv = std::sqrt(s2);
                    amplitude *= sv;
                    phase = detail::kTwoPiF * imp.magnitude *
                            (glm::dot(v, d) - vn * glm::dot(d, n)) / sv;
                    break;
                }
                case ImpulseOrientation::Fixed:
                    phase = detail::kTwoPiF * (fx0 * glm::dot(d, f.t) + fy0 * glm::dot(d, f.b));
                    break;
                case ImpulseOrientation::PlaneAngle:
                    phase =
                        detail::kTwoPiF * imp.magnitude *
                        (std::cos(imp.o0) * glm::dot(d, f.t) + std::sin(imp.o0) * glm::dot(d, f.b));
                    break;
            }
            sum +=
                amplitude * std::exp(-piA2 * d2) * detail::windowOf(lattice_, d2) * std::cos(phase);
        });
    return static_cast<float>(params_.K) * sum;
}

detail::Job3D detail::surfaceJob(const GaborParams& p, const Lattice3D& l, const PlaneFrame& f,
                                 glm::vec3 x) {
    Job3D job;
    job.p = x;
    job.t = f.t;
    job.b = f.b;
    job.n = f.n;
    job.K = static_cast<float>(p.K);
    job.piA2 = static_cast<float>(std::numbers::pi * p.a * p.a);
    job.magnitude = l.magnitude;
    job.fx0 = l.magnitude * std::cos(l.fixedAngle);
    job.fy0 = l.magnitude * std::sin(l.fixedAngle);
    return job;
}

float SurfaceNoise::evaluate(const SurfacePoint& s) const {
    const detail::PlaneFrame f = detail::planeFrame(s, usesDirection());
    if (!f.valid || !detail::usablePoint3(s.p, lattice_.r)) return 0.0f;
    detail::Job3D job = detail::surfaceJob(params_, lattice_, f, s.p);
    job.kind = detail::Job3DKind::SurfaceUnfiltered;
    return detail::evaluate3D(lattice_, job, nullptr);
}

float SurfaceNoise::evaluateFiltered(const SurfacePoint& s, glm::vec3 dpdx, glm::vec3 dpdy,
                                     const FilterOptions& options, FilterStats* stats) const {
    const detail::PlaneFrame f = detail::planeFrame(s, usesDirection());
    const glm::dmat2 M = f.valid ? detail::planeJacobian(f, dpdx, dpdy) : glm::dmat2(0.0);
    return filteredInFrame(s, f, M, options, stats, false);
}

float SurfaceNoise::evaluateFilteredScalar(const SurfacePoint& s, glm::vec3 dpdx, glm::vec3 dpdy,
                                           const FilterOptions& options, FilterStats* stats) const {
    const detail::PlaneFrame f = detail::planeFrame(s, usesDirection());
    const glm::dmat2 M = f.valid ? detail::planeJacobian(f, dpdx, dpdy) : glm::dmat2(0.0);
    return filteredInFrame(s, f, M, options, stats, true);
}

float SurfaceNoise::evaluateFiltered(const SurfacePoint& s, const TangentFrame& frame,
                                     const glm::mat2& M, const FilterOptions& options,
                                     FilterStats* stats) const {
    const detail::PlaneFrame f = detail::planeFrame(s, usesDirection());
    const glm::dmat2 Mf = f.valid ? detail::planeJacobian(f, frame, M) : glm::dmat2(0.0);
    return filteredInFrame(s, f, Mf, options, stats, false);
}

float SurfaceNoise::filteredInFrame(const SurfacePoint& s, const detail::PlaneFrame& f,
                                    const glm::dmat2& M, const FilterOptions& options,
                                    FilterStats* stats, bool scalar) const {
    const float fx0 = lattice_.magnitude * std::cos(lattice_.fixedAngle);
    const float fy0 = lattice_.magnitude * std::sin(lattice_.fixedAngle);
    return detail::filteredInPlane(
        lattice_, plane_, s.p, f, M, options, stats, scalar,
        [&] { return scalar ? evaluateScalar(s) : evaluate(s); },
        [&](const detail::PlaneFootprint& fp) {
            detail::Job3D job = detail::surfaceJob(params_, lattice_, f, s.p);
            job.kind = detail::Job3DKind::SurfaceFiltered;
            job.footprint = &fp;
            return detail::evaluate3D(lattice_, job, stats);
        },
        [&](const detail::RawImpulse& imp, float, detail::PlaneKernel& k) {
            return detail::surfacePlaneKernel(lattice_, f, imp, fx0, fy0, k);
        });
}

}  // namespace gabor
