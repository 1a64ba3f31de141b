// Surface Gabor noise (Lagae et al. 2009): 2D Gabor kernels in the tangent plane of
// each shading point, their impulses drawn in 3D, so a surface needs no UV parameterisation.
// Every quantity is defined from (p, n) and the direction field alone, never from a tangent
// frame, so the pattern has no seam where frames flip. Immutable; one instance serves every thread.
#pragma once

#include <glm/mat2x2.hpp>
#include <glm/vec3.hpp>

#include "gabor/filter.h"
#include "gabor/noise.h"
#include "gabor/params.h"
#include "gabor/solid_noise.h"
#include "gabor/surface_geometry.h"

namespace gabor {

// With d = p - x_i = d_t + h n (d_t in the tangent plane), impulse i contributes
//   K w_i s_i exp(-pi a^2 h^2) exp(-pi a^2 |d_t|^2) cos(2 pi F_i . d_t),   |d| < r,
// the 2D kernel at the projected offset, weighted by a Gaussian in the distance h to the plane
// (the two factors are the 3D envelope, so its 5% cut is a sphere of radius r and the 3 x 3 x 3
// cells of side r hold every contributing impulse). The frequency F_i lies in the tangent plane:
//  - isotropic (and band-limited with the whole w0 circle): impulse i draws a unit vector v_i
//    uniform on the sphere; F_i = F0 v_t / |v_t| with v_t its tangential part and s_i = |v_t|.
//    The direction is uniform in the plane; the factor |v_t| makes the kernel fade where v_i
//    turns parallel to n, where its in-plane direction would swing around (so the noise is
//    Lipschitz in n everywhere), and E[s^2] = 2/3;
//  - anisotropic: F_i = F0 (cos w0 t + sin w0 b), t = the direction field projected onto the
//    plane, b = n x t; s_i = 1;
//  - band-limited with a partial w0 range: angle uniform in [w0Min, w0Max] from t, |F| uniform in
//    [F0Min, F0Max]; s_i = 1. With the whole circle, like isotropic with |F| drawn.
// Where the field's projection vanishes (the field is parallel to n) the orientation is undefined
// and the noise returns its mean 0; that is a singularity of the field, not of the noise.
class SurfaceNoise {
public:
    // Throws std::invalid_argument with validateParams()'s message when params are invalid.
    explicit SurfaceNoise(const GaborParams& params);

    const GaborParams& params() const { return params_; }
    float radius() const { return lattice_.r; }
    // Poisson density of impulses per unit volume: impulses per kernel / (4/3 pi r^3).
    double impulseDensity() const { return lattice_.density; }
    double meanImpulsesPerCell() const { return lattice_.meanPerCell; }
    int maxImpulsesPerCell() const { return lattice_.cap; }
    const detail::Lattice3D& lattice() const { return lattice_; }
    // The 2D noise of the same parameters, which carries the filter maths in the tangent plane
    // (for evaluators outside this class: the gradient, gradient.h).
    const GaborNoise& planeNoise() const { return plane_; }
    // True when kernels are oriented relative to SurfacePoint::direction (anisotropic noise, and
    // band-limited noise with a partial w0 range).
    bool usesDirection() const { return lattice_.orientation != ImpulseOrientation::Sphere; }

    void cellImpulses(glm::ivec3 cell, CellImpulses3D& out) const;

    // Unfiltered noise at s. A zero or non-finite normal or position, a missing or normal-parallel
    // direction where one is used, or |p| beyond 2^24 r, gives the mean 0.
    float evaluate(const SurfacePoint& s) const;
    // The same, one impulse at a time with no SIMD: the reference of the fast path.
    float evaluateScalar(const SurfacePoint& s) const;

    // Filtered by the pixel footprint (dpdx, dpdy: screen derivatives of p, noise units): each
    // kernel is a 2D Gabor kernel in the tangent plane, convolved exactly with the footprint's
    // Gaussian there (DESIGN §4 with J = the tangent-plane Jacobian). Zero footprint or sigma 0:
    // evaluate(s) exactly. A footprint so large that every kernel falls below
    // options.minAmplitude gives the mean 0 without visiting a cell.
    float evaluateFiltered(const SurfacePoint& s, glm::vec3 dpdx, glm::vec3 dpdy,
                           const FilterOptions& options = {}, FilterStats* stats = nullptr) const;
    // The same with M already expressed in the caller's tangent frame (tangentJacobian()); the
    // value does not depend on which frame, up to float rounding.
    float evaluateFiltered(const SurfacePoint& s, const TangentFrame& frame, const glm::mat2& M,
                           const FilterOptions& options = {}, FilterStats* stats = nullptr) const;
    // The filtered sum one impulse at a time with no SIMD: the reference of the fast path.
    float evaluateFilteredScalar(const SurfacePoint& s, glm::vec3 dpdx, glm::vec3 dpdy,
                                 const FilterOptions& options = {},
                                 FilterStats* stats = nullptr) const;

private:
    float filteredInFrame(const SurfacePoint& s, const detail::PlaneFrame& frame,
                          const glm::dmat2& M, const FilterOptions& options, FilterStats* stats,
                          bool scalar) const;

    GaborParams params_;
    detail::Lattice3D lattice_;
    GaborNoise plane_;  // carries the 2D filter maths (FootprintFilter) in the tangent plane
};

// E[s^2] of the surface kernels' weight factor: 2/3 for kernels oriented by a random 3D vector
// (isotropic, band-limited over the whole circle), 1 otherwise.
double surfaceWeightMeanSquare(const GaborParams& params);

// Variance of surface noise on a plane (untruncated kernels): integrating the Gaussian in h
// leaves 2D Gabor noise of density lambda_3 / (a sqrt 2), so
//   sigma^2 = lambda_3 / (a sqrt 2) E[s^2] (1/3) K^2 / (4 a^2) (1 + E[exp(-2 pi F0^2 / a^2)]),
// the 2D formula (analyticVariance) with that density and weight. With the default 3D density
// this is 0.543 E[s^2] times the 2D noise's variance for the same parameters.
double analyticSurfaceVariance(const GaborParams& params);

// Variance of filtered surface noise on a plane: the 2D filtered variance
// (analyticFilteredVariance) of the tangent-plane Jacobian, scaled as above. `direction` is the
// field (read when the noise uses one, as by SurfaceNoise); non-finite input gives 0.
double analyticSurfaceVariance(const GaborParams& params, glm::dvec3 n, glm::dvec3 direction,
                               glm::dvec3 dpdx, glm::dvec3 dpdy, double sigmaPixels = 0.5);

}  // namespace gabor
