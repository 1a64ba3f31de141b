// Solid 3D Gabor noise: parameters, construction and the scalar reference evaluation.
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "gabor/solid_noise.h"
#include "solid_internal.h"
#include "surface_simd.h"

namespace gabor {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

bool fullCircle(const GaborParams& p) {
    return p.w0Max - p.w0Min >= kTwoPi * (1.0 - 1e-12);
}

GaborParams checked(const SolidParams& params) {
    if (std::string error = validateSolidParams(params); !error.empty()) {
        throw std::invalid_argument(error);
    }
    return params.noise;
}

// The 2D noise whose FootprintFilter filters the kernels in the tangent plane. A kernel's
// tangential frequency F_t can be anything from 0 to |F|, so the filter must bound its kernels
// as band-limited noise with F0 from 0 (its early exit and cut then hold for every kernel).
GaborParams planeParams(const SolidParams& sp) {
    GaborParams p = checked(sp);
    const double fMax = p.type == NoiseType::BandLimited ? p.F0Max : p.F0;
    p.type = NoiseType::BandLimited;
    p.F0Min = 0.0;
    p.F0Max = fMax;
    p.w0Min = 0.0;
    p.w0Max = kTwoPi;
    return p;
}

glm::vec3 unitOrZero(glm::dvec3 d) {
    const double len = glm::length(d);
    return len > 0.0 && std::isfinite(len) ? glm::vec3(d / len) : glm::vec3(0.0f);
}

}  // namespace

std::string validateSolidParams(const SolidParams& sp) {
    if (std::string error = validateParams(sp.noise); !error.empty()) return error;
    const GaborParams& p = sp.noise;
    std::ostringstream s;
    if (p.type == NoiseType::Anisotropic) {
        const glm::dvec3 d = sp.direction;
        const double len = glm::length(d);
        if (!std::isfinite(len) || !(len > 0.0)) {
            s << "direction = (" << d.x << ", " << d.y << ", " << d.z
              << "): must be finite and non-zero";
        }
    } else if (p.type == NoiseType::BandLimited && !fullCircle(p)) {
        s << "w0-range = [" << p.w0Min << ", " << p.w0Max
          << "]: solid noise draws its kernel directions over the whole sphere, so the range "
             "must span 2 pi";
    }
    return s.str();
}

SolidNoise::SolidNoise(const SolidParams& params)
    : params_(params),
      lattice_(detail::makeLattice(checked(params), params.noise.type == NoiseType::Anisotropic
                                                        ? ImpulseOrientation::Fixed
                                                        : ImpulseOrientation::Sphere)),
      direction_(unitOrZero(params.direction)),
      plane_(planeParams(params)) {}

void SolidNoise::cellImpulses(glm::ivec3 cell, CellImpulses3D& out) const {
    detail::drawCell(lattice_, cell, out);
    if (lattice_.orientation == ImpulseOrientation::Fixed) {
        out.dirX.assign(out.count, direction_.x);
        out.dirY.assign(out.count, direction_.y);
        out.dirZ.assign(out.count, direction_.z);
    }
}

float SolidNoise::evaluateScalar(glm::vec3 p) const {
    if (!detail::usablePoint3(p, lattice_.r)) return 0.0f;
    const auto piA2 = static_cast<float>(std::numbers::pi * params_.noise.a * params_.noise.a);
    const bool fixed = lattice_.orientation == ImpulseOrientation::Fixed;
    float sum = 0.0f;
    detail::forEachNearImpulse(
        lattice_, p, [&](const detail::RawImpulse& imp, glm::vec3 d, float d2) {
            const glm::vec3 dir = fixed ? direction_ : detail::sphereDirection(imp.o0, imp.o1);
            const float phase = detail::kTwoPiF * imp.magnitude * glm::dot(dir, d);
            sum += imp.weight * std::exp(-piA2 * d2) * detail::windowOf(lattice_, d2) *
                   std::cos(phase);
        });
    return static_cast<float>(params_.noise.K) * sum;
}

float SolidNoise::evaluate(glm::vec3 p) const {
    if (!detail::usablePoint3(p, lattice_.r)) return 0.0f;
    detail::Job3D job;
    job.kind = detail::Job3DKind::SolidUnfiltered;
    job.p = p;
    job.K = static_cast<float>(params_.noise.K);
    job.piA2 = static_cast<float>(std::numbers::pi * params_.noise.a * params_.noise.a);
    job.magnitude = lattice_.magnitude;
    job.direction = direction_;
    return detail::evaluate3D(lattice_, job, nullptr);
}

}  // namespace gabor
