// Shared by the surface, sliced and solid noise tests: the modes they run, orthonormal bases of
// test planes and footprints in them, and the impulses around a point as a flat list (positions in
// noise units) from which tests build independent references and per-impulse bounds.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

#include <glm/glm.hpp>

#include "gabor/params.h"
#include "gabor/solid_noise.h"
#include "gabor/surface_noise.h"

namespace gabor::test {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The surface modes: the three types, band-limited once with a partial w0 range (oriented by
// the field) and once over the whole circle (frame-free).
enum class SurfaceMode { Anisotropic, Isotropic, BandLimitedPartial, BandLimitedFull };

inline constexpr SurfaceMode kSurfaceModes[] = {SurfaceMode::Anisotropic, SurfaceMode::Isotropic,
                                                SurfaceMode::BandLimitedPartial,
                                                SurfaceMode::BandLimitedFull};

inline std::string modeName(SurfaceMode m) {
    switch (m) {
        case SurfaceMode::Anisotropic:
            return "anisotropic";
        case SurfaceMode::Isotropic:
            return "isotropic";
        case SurfaceMode::BandLimitedPartial:
            return "bandlimited-partial";
        case SurfaceMode::BandLimitedFull:
            return "bandlimited-full";
    }
    return "";
}

inline GaborParams surfaceParams(SurfaceMode m) {
    GaborParams p;  // a = 0.05 (r = 19.5), F0 = 0.0625, 64 impulses per kernel
    switch (m) {
        case SurfaceMode::Anisotropic:
            p.type = NoiseType::Anisotropic;
            p.w0 = std::numbers::pi / 6.0;
            break;
        case SurfaceMode::Isotropic:
            p.type = NoiseType::Isotropic;
            break;
        case SurfaceMode::BandLimitedPartial:
            p.type = NoiseType::BandLimited;
            p.F0Min = 0.03;
            p.F0Max = 0.09;
            p.w0Min = 0.3;
            p.w0Max = 2.0;
            break;
        case SurfaceMode::BandLimitedFull:
            p.type = NoiseType::BandLimited;
            p.F0Min = 0.03;
            p.F0Max = 0.09;
            p.w0Min = 0.0;
            p.w0Max = kTwoPi;
            break;
    }
    return p;
}

// Solid modes: anisotropic along an oblique direction, isotropic, band-limited in |F|.
inline constexpr NoiseType kSolidTypes[] = {NoiseType::Anisotropic, NoiseType::Isotropic,
                                            NoiseType::BandLimited};

inline SolidParams solidParams(NoiseType type) {
    SolidParams sp;
    sp.noise.type = type;
    sp.direction = glm::dvec3(0.48, -0.6, 0.64);
    if (type == NoiseType::BandLimited) {
        sp.noise.F0Min = 0.03;
        sp.noise.F0Max = 0.09;
    }
    return sp;
}

// The tests that hold surface and solid noise to one bound run check(noise, sigma, name) for
// every surface mode, then for solid noise of every type; sigma is the noise's standard
// deviation (on a plane for surface noise), name says which noise it is.
template <class Check>
void forEachSurfaceAndSolidNoise(Check&& check) {
    for (SurfaceMode mode : kSurfaceModes) {
        const GaborParams p = surfaceParams(mode);
        check(SurfaceNoise(p), std::sqrt(analyticSurfaceVariance(p)), modeName(mode));
    }
    for (NoiseType type : kSolidTypes) {
        const SolidParams sp = solidParams(type);
        check(SolidNoise(sp), std::sqrt(analyticSolidVariance(sp)),
              "solid " + std::string(toString(type)));
    }
}

// The evaluators such a check calls, by the noise: unfiltered at a surface point (fast, and the
// scalar reference) and filtered in the tangent plane (either entry point: dpdx and dpdy, or a
// caller's frame and M; the sliced evaluation for solid noise).
inline float unfilteredAt(const SurfaceNoise& n, const SurfacePoint& s) {
    return n.evaluate(s);
}
inline float unfilteredAt(const SolidNoise& n, const SurfacePoint& s) {
    return n.evaluate(s.p);
}
inline float unfilteredScalarAt(const SurfaceNoise& n, const SurfacePoint& s) {
    return n.evaluateScalar(s);
}
inline float unfilteredScalarAt(const SolidNoise& n, const SurfacePoint& s) {
    return n.evaluateScalar(s.p);
}
template <class... Args>
float filteredAt(const SurfaceNoise& n, const SurfacePoint& s, const Args&... args) {
    return n.evaluateFiltered(s, args...);
}
template <class... Args>
float filteredAt(const SolidNoise& n, const SurfacePoint& s, const Args&... args) {
    return n.evaluateSliced(s, args...);
}

// An exactly orthonormal right-handed basis (t, b, n) in double, t along `hint`'s tangential part.
struct PlaneBasis {
    glm::dvec3 t, b, n;
};
inline PlaneBasis planeBasis(glm::dvec3 n, glm::dvec3 hint) {
    n = glm::normalize(n);
    const glm::dvec3 t = glm::normalize(hint - glm::dot(hint, n) * n);
    return {t, glm::cross(n, t), n};
}

// A footprint in the plane of f: singular values s1, s2 along directions at angle theta.
inline void footprint(const PlaneBasis& f, double s1, double s2, double theta, glm::dvec3& dpdx,
                      glm::dvec3& dpdy) {
    const double c = std::cos(theta), s = std::sin(theta);
    dpdx = s1 * (c * f.t + s * f.b);
    dpdy = s2 * (-s * f.t + c * f.b);
}

// One impulse of the lattice, in noise units.
struct Impulse3D {
    glm::dvec3 position;
    double weight = 0.0, magnitude = 0.0;
    glm::dvec3 direction{0.0};  // unit vector (Sphere or solid Fixed orientation)
    double angle = 0.0;         // in-plane angle (PlaneAngle or surface Fixed orientation)
};

// Every impulse of the cells within `reachCells` (in each axis) of the cell holding x.
template <class Noise>
std::vector<Impulse3D> impulsesAround(const Noise& noise, glm::dvec3 x, int reachCells) {
    const double r = noise.radius();
    const glm::ivec3 base(glm::floor(x / r));
    std::vector<Impulse3D> out;
    CellImpulses3D imp;
    for (int k = -reachCells; k <= reachCells; ++k) {
        for (int j = -reachCells; j <= reachCells; ++j) {
            for (int i = -reachCells; i <= reachCells; ++i) {
                const glm::ivec3 c = base + glm::ivec3(i, j, k);
                noise.cellImpulses(c, imp);
                for (int q = 0; q < imp.count; ++q) {
                    Impulse3D e;
                    e.position = (glm::dvec3(c) + glm::dvec3(imp.u[q], imp.v[q], imp.w[q])) * r;
                    e.weight = imp.weight[q];
                    e.magnitude = imp.magnitude[q];
                    if (!imp.dirX.empty()) {
                        e.direction = glm::dvec3(imp.dirX[q], imp.dirY[q], imp.dirZ[q]);
                    }
                    if (!imp.angle.empty()) e.angle = imp.angle[q];
                    out.push_back(e);
                }
            }
        }
    }
    return out;
}

// The unfiltered surface kernel of one impulse at y with unit normal n, in double, without the
// cut: K w s exp(-pi a^2 |d|^2) cos(2 pi F_t . d_t). (t, b) is the plane frame the field
// orientation is measured in (t along the field), unused by frame-free modes.
inline double surfaceKernel(const GaborParams& p, const Impulse3D& imp, glm::dvec3 y,
                            const PlaneBasis& f, bool frameFree) {
    const glm::dvec3 d = y - imp.position;
    const double env = std::exp(-std::numbers::pi * p.a * p.a * glm::dot(d, d));
    if (frameFree) {
        const glm::dvec3 vt = imp.direction - glm::dot(imp.direction, f.n) * f.n;
        const double s = glm::length(vt);
        if (s == 0.0) return 0.0;
        return p.K * imp.weight * s * env * std::cos(kTwoPi * imp.magnitude * glm::dot(vt, d) / s);
    }
    const glm::dvec3 F = imp.magnitude * (std::cos(imp.angle) * f.t + std::sin(imp.angle) * f.b);
    return p.K * imp.weight * env * std::cos(kTwoPi * glm::dot(F, d));
}

// The 3D solid kernel of one impulse at y, without the cut.
inline double solidKernel(const GaborParams& p, const Impulse3D& imp, glm::dvec3 y) {
    const glm::dvec3 d = y - imp.position;
    return p.K * imp.weight * std::exp(-std::numbers::pi * p.a * p.a * glm::dot(d, d)) *
           std::cos(kTwoPi * imp.magnitude * glm::dot(imp.direction, d));
}

// The same by noise, for checks run by forEachSurfaceAndSolidNoise: the kernel of one impulse
// at y (f: the plane frame at y, t along the field), the noise's 2D parameters, and whether its
// kernels are oriented without the field (frame-free).
inline double kernelAt(const SurfaceNoise& n, const Impulse3D& imp, glm::dvec3 y,
                       const PlaneBasis& f) {
    return surfaceKernel(n.params(), imp, y, f, !n.usesDirection());
}
inline double kernelAt(const SolidNoise& n, const Impulse3D& imp, glm::dvec3 y, const PlaneBasis&) {
    return solidKernel(n.params().noise, imp, y);
}
inline const GaborParams& gaborParams(const SurfaceNoise& n) {
    return n.params();
}
inline const GaborParams& gaborParams(const SolidNoise& n) {
    return n.params().noise;
}
inline bool frameFree(const SurfaceNoise& n) {
    return !n.usesDirection();
}
inline bool frameFree(const SolidNoise&) {
    return false;
}

// True for surface noise, false for solid noise (the checks that differ between them).
template <class Noise>
inline constexpr bool kIsSurface = std::is_same_v<std::decay_t<Noise>, SurfaceNoise>;

}  // namespace gabor::test
