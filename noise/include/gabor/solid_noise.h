// Solid (3D) Gabor noise for volumes, and sliced solid noise for surfaces (Lagae & Drettakis
// 2011): the 3D kernels cut by the tangent plane, so that a surface shows the solid pattern and
// yet filters as 2D noise in that plane. Also the 3D Poisson impulse lattice that surface noise
// (surface_noise.h) shares. Immutable after construction; one instance serves every thread.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat2x2.hpp>
#include <glm/vec3.hpp>

#include "gabor/filter.h"
#include "gabor/noise.h"
#include "gabor/params.h"
#include "gabor/surface_geometry.h"

namespace gabor {

// The impulses of one 3D cell, structure-of-arrays. Positions (u, v, w) are in cell units,
// [0, 1)^3 inside the cell. Each kernel's frequency has magnitude `magnitude` and either a 3D unit
// direction (dirX, dirY, dirZ) or, for kernels oriented in the tangent plane relative to a
// direction field, an angle from that field (radians); the other arrays are left empty.
struct CellImpulses3D {
    std::vector<float> u, v, w, weight, magnitude;
    std::vector<float> dirX, dirY, dirZ;
    std::vector<float> angle;
    int count = 0;
};

// What follows each impulse's position and weight in its cell's stream.
enum class ImpulseOrientation {
    Fixed,       // nothing: every kernel has the noise's one direction (or angle)
    Sphere,      // a unit vector uniform on the sphere (two draws: z in [-1, 1], azimuth)
    PlaneAngle,  // an angle in [w0Min, w0Max] from the tangent direction field (one draw)
};

namespace detail {

// The 3D impulse process: cells of side r (the kernel's truncation radius), a Poisson number of
// impulses per cell from the cell's own stream (cellSeed3D), density impulses-per-kernel /
// (4/3 pi r^3), so that on average `impulsesPerKernel` kernels reach any point (as in 2D, where
// the density is impulses-per-kernel / (pi r^2)). Draws per impulse, in stream order: u, v, w,
// weight in [-1, 1), the magnitude (band-limited only), then the orientation's draws.
struct Lattice3D {
    float r = 0.0f;
    double density = 0.0;
    double meanPerCell = 0.0;
    double expMinusMean = 0.0;
    int cap = 0;
    std::uint32_t seed = 1;
    Seeding seeding = Seeding::Mixed;
    ImpulseOrientation orientation = ImpulseOrientation::Sphere;
    bool drawsMagnitude = false;
    float magnitude = 0.0f;                          // when not drawn
    float magnitudeLo = 0.0f, magnitudeSpan = 0.0f;  // band-limited: lo + span u
    float angleLo = 0.0f, angleSpan = 0.0f;          // PlaneAngle: lo + span u
    float fixedAngle = 0.0f;                         // surface noise, Fixed: w0 in the plane
    bool smooth = false;  // Window::Smooth: each envelope times (1 - |d|^2 / r^2)^2
    float invR2 = 0.0f;   // 1 / r^2
};

Lattice3D makeLattice(const GaborParams& params, ImpulseOrientation orientation);
struct PlaneFrame;

}  // namespace detail

struct SolidParams {
    // K, a, impulses per kernel, seed and seeding as for 2D noise; F0 is |F|. Band-limited noise
    // draws |F| uniform in [F0Min, F0Max]. Isotropic and band-limited kernels point uniformly
    // over the sphere, so w0 is not read and the w0 range must be the whole circle.
    GaborParams noise;
    // Anisotropic noise: F = F0 direction / |direction|.
    glm::dvec3 direction{0.0, 0.0, 1.0};
};

// Empty when valid, else one line naming the parameter (validateParams' messages included).
std::string validateSolidParams(const SolidParams& params);

class SolidNoise {
public:
    // Throws std::invalid_argument with validateSolidParams()'s message when params are invalid.
    explicit SolidNoise(const SolidParams& params);

    const SolidParams& params() const { return params_; }
    float radius() const { return lattice_.r; }
    // Poisson density of impulses per unit volume.
    double impulseDensity() const { return lattice_.density; }
    double meanImpulsesPerCell() const { return lattice_.meanPerCell; }
    int maxImpulsesPerCell() const { return lattice_.cap; }
    const detail::Lattice3D& lattice() const { return lattice_; }
    // Anisotropic noise: the unit direction of F, as the evaluators use it; the 2D noise that
    // carries the filter maths in the tangent plane (both for the gradient, gradient.h).
    glm::vec3 unitDirection() const { return direction_; }
    const GaborNoise& planeNoise() const { return plane_; }

    void cellImpulses(glm::ivec3 cell, CellImpulses3D& out) const;

    // N(p) = K sum_i w_i exp(-pi a^2 |d|^2) cos(2 pi F_i . d), d = p - x_i, over the impulses
    // with |d| < r (3 x 3 x 3 cells). NaN or inf, or |p| beyond 2^24 r, gives the mean 0.
    float evaluate(glm::vec3 p) const;
    // The same, one impulse at a time with no SIMD: the reference of the fast path.
    float evaluateScalar(glm::vec3 p) const;

    // Sliced solid noise at a surface point, filtered by the pixel footprint (dpdx, dpdy: the
    // point's screen derivatives in noise units). Each kernel restricted to the tangent plane is
    // K exp(-pi a^2 h^2) exp(-pi a^2 |d_t|^2) cos(2 pi F_t . d_t + 2 pi F_n h) with d = d_t + h n:
    // a 2D Gabor kernel of frequency F_t (F's tangential part) and phase 2 pi F_n h, filtered as
    // in DESIGN §4 (the phase passes through unchanged). Unfiltered (zero footprint or sigma 0)
    // it is evaluate(p) whatever the normal. A zero or non-finite normal, or non-finite input,
    // gives the mean 0; a footprint so large that every kernel falls below
    // options.minAmplitude gives 0 without visiting a cell.
    float evaluateSliced(const SurfacePoint& s, glm::vec3 dpdx, glm::vec3 dpdy,
                         const FilterOptions& options = {}, FilterStats* stats = nullptr) const;
    // The same with the Jacobian M already expressed in the caller's tangent frame (see
    // tangentJacobian()); the result does not depend on the frame, up to float rounding.
    float evaluateSliced(const SurfacePoint& s, const TangentFrame& frame, const glm::mat2& M,
                         const FilterOptions& options = {}, FilterStats* stats = nullptr) const;
    // The filtered sum one impulse at a time with no SIMD: the reference of the fast path.
    float evaluateSlicedScalar(const SurfacePoint& s, glm::vec3 dpdx, glm::vec3 dpdy,
                               const FilterOptions& options = {},
                               FilterStats* stats = nullptr) const;

private:
    float slicedInFrame(glm::vec3 p, const detail::PlaneFrame& frame, const glm::dmat2& M,
                        const FilterOptions& options, FilterStats* stats, bool scalar) const;

    SolidParams params_;
    detail::Lattice3D lattice_;
    glm::vec3 direction_;  // anisotropic: unit direction of F
    GaborNoise plane_;     // carries the 2D filter maths (FootprintFilter) in the tangent plane
};

// Variance of solid noise (untruncated kernels): lambda E[w^2] K^2 (1 + E[exp(-2 pi |F|^2 / a^2)])
// / (2 (2 a^2)^(3/2)), lambda the 3D density. Sliced noise on a plane is solid noise restricted
// to it, so this is its unfiltered variance on any plane too.
double analyticSolidVariance(const SolidParams& params);

// Variance of filtered sliced noise on a plane of normal n with footprint (dpdx, dpdy):
// lambda K^2 / (12 sqrt(2) a^3 sqrt(det N)) E_F[exp(-2 pi F_t^T M F_t)
// (1 + exp(-2 pi F_n^2 / a^2) exp(-2 pi F_t^T G F_t / a^2))], with N, M, G the matrices of the
// 2D filter (filter.h) for this footprint; the expectation over F on the sphere is exact in
// azimuth (Bessel I0) and by Gauss-Legendre quadrature in elevation and magnitude. A zero
// footprint gives analyticSolidVariance(); non-finite input gives 0.
double analyticSlicedVariance(const SolidParams& params, glm::dvec3 n, glm::dvec3 dpdx,
                              glm::dvec3 dpdy, double sigmaPixels = 0.5);

}  // namespace gabor
