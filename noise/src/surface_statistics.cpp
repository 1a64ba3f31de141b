// Closed-form variance of surface noise on a plane, unfiltered and filtered: 2D Gabor noise of
// density lambda_3 / (a sqrt 2) once the Gaussian weight in the distance to the plane is
// integrated out, with the kernel weights scaled by s (E[s^2] = 2/3 for frame-free orientations).
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "gabor/filter.h"
#include "gabor/statistics.h"
#include "gabor/surface_noise.h"
#include "solid_internal.h"
#include "window_statistics.h"

namespace gabor {
namespace {

bool finite3(glm::dvec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool frameFree(const GaborParams& p) {
    return p.type == NoiseType::Isotropic ||
           (p.type == NoiseType::BandLimited &&
            p.w0Max - p.w0Min >= 2.0 * std::numbers::pi * (1.0 - 1e-12));
}

// lambda_3 / (a sqrt 2) E[s^2] / lambda_2: what turns the 2D formulas into the surface ones.
double planeScale(const GaborParams& p) {
    const double r = kernelRadius(p.a);
    const double lambda3 = p.impulsesPerKernel / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    return lambda3 / (p.a * std::numbers::sqrt2) * surfaceWeightMeanSquare(p) / impulseDensity(p);
}

}  // namespace

double surfaceWeightMeanSquare(const GaborParams& p) { return frameFree(p) ? 2.0 / 3.0 : 1.0; }

namespace {

// The smooth window is spherical (of |d|^2 / r^2 in 3D), so its plane's kernels are not the 2D
// ones: lambda_3 E[s^2] E[w^2] times the 3D energy of each kernel.
double smoothSurfaceVariance(const GaborParams& p, const glm::dmat2& J, double sigmaPixels) {
    const double r = kernelRadius(p.a);
    const double lambda3 = p.impulsesPerKernel / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    return lambda3 * surfaceWeightMeanSquare(p) / 3.0 *
           detail::smoothFilteredEnergy(p, J, sigmaPixels, 3);
}

}  // namespace

double analyticSurfaceVariance(const GaborParams& p) {
    if (p.window == Window::Smooth) return smoothSurfaceVariance(p, glm::dmat2(0.0), 0.5);
    return planeScale(p) * analyticVariance(p);
}

double analyticSurfaceVariance(const GaborParams& p, glm::dvec3 n, glm::dvec3 direction,
                               glm::dvec3 dpdx, glm::dvec3 dpdy, double sigmaPixels) {
    const double ln = glm::length(n);
    if (!finite3(n) || !(ln > 0.0) || !std::isfinite(ln) || !finite3(dpdx) || !finite3(dpdy) ||
        !std::isfinite(sigmaPixels)) {
        return 0.0;
    }
    const glm::dvec3 nh = n / ln;
    glm::dvec3 t;
    if (frameFree(p)) {
        t = glm::dvec3(tangentFrame(glm::vec3(nh)).t);
        t = glm::normalize(t - glm::dot(t, nh) * nh);
    } else {
        // Angles are measured from the field's tangential part, as SurfaceNoise measures them.
        const glm::dvec3 ut = direction - glm::dot(direction, nh) * nh;
        const double lt = glm::length(ut);
        if (!finite3(direction) || !(lt > 1e-6 * glm::length(direction))) return 0.0;
        t = ut / lt;
    }
    const glm::dvec3 b = glm::cross(nh, t);
    const glm::dmat2 J(glm::dot(dpdx, t), glm::dot(dpdx, b), glm::dot(dpdy, t), glm::dot(dpdy, b));
    if (p.window == Window::Smooth) return smoothSurfaceVariance(p, J, sigmaPixels);
    return planeScale(p) * analyticFilteredVariance(p, J, sigmaPixels);
}

}  // namespace gabor
