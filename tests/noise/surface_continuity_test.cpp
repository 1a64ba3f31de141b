// Continuity of surface noise where tangent frames misbehave: across the poles of spheres (a
// frame built from a fixed "up" vector turns around there) and up to the edges of a cube (the
// normal jumps). The noise is a function of (p, n) alone, Lipschitz in both, so:
//  - on a smooth surface, values 1e-4 r apart differ by less than a per-impulse bound from the
//    gradients in p and n, plus the 5% jumps of kernels cut on the way, plus float rounding;
//  - at a crease (a cube edge) the normal is discontinuous, and so, like the shading, is the
//    pattern: each face is continuous up to the edge, where its value is the noise at the edge
//    point with that face's normal. The two faces' edge values differ by at most the bound of
//    the normal's turn (the pattern folds over the edge); sliced noise, being the solid noise
//    at the point, is exactly continuous across the crease.
// The filtered noise uses a frame only to read the Jacobian; values with a frame that flips
// across a pole, or with the evaluator's own frame (which flips at the equator), match a
// smooth frame to float rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/glm.hpp>

#include "gabor/solid_noise.h"
#include "gabor/statistics.h"
#include "gabor/surface_noise.h"
#include "surface_test_util.h"

namespace gabor::test {
namespace {

const glm::dvec3 kField(1.0, 0.3, 0.1);
constexpr double kPi = std::numbers::pi;

double distanceToSegment(glm::dvec3 q, glm::dvec3 p0, glm::dvec3 p1) {
    const glm::dvec3 s = p1 - p0, t = q - p0;
    const double ss = glm::dot(s, s);
    const double u = ss > 0.0 ? std::clamp(glm::dot(t, s) / ss, 0.0, 1.0) : 0.0;
    return glm::length(t - u * s);
}

// Length of the field's tangential part for normal n (the oriented modes divide by it).
double tangential(glm::dvec3 u, glm::dvec3 n) { return glm::length(u - glm::dot(u, n) * n); }

// Its smallest value while the normal turns from n0 to n1 along the great circle (sampled
// finely; the 1% margin covers what lies between samples).
double minTangentialAlong(glm::dvec3 n0, glm::dvec3 n1) {
    const double angle = std::atan2(glm::length(glm::cross(n0, n1)), glm::dot(n0, n1));
    const glm::dvec3 w = glm::normalize(n1 - glm::dot(n1, n0) * n0);
    double m = tangential(kField, n0);
    for (int i = 1; i <= 1000; ++i) {
        const double t = angle * i / 1000.0;
        m = std::min(m, tangential(kField, std::cos(t) * n0 + std::sin(t) * w));
    }
    return 0.99 * m;
}

// What |N(p1, n1) - N(p0, n0)| may be, impulse by impulse. A kernel K w s exp(-pi a^2 |d|^2)
// cos(phase) changes by at most K |w| exp(-pi a^2 rhoMin^2) times
//  - in p: |dp| (2 pi a^2 min(rhoMax, r) + 2 pi |F|) (envelope and phase gradients, |s| <= 1);
//  - in n, per radian the normal turns (`turn`): with s cos(phase) = |v_t| cos(2 pi |F| v_t.d /
//    |v_t|), its gradient in v_t is at most 1 + 2 pi |F| |d| and v_t moves by at most the
//    normal's turn, so (1 + 2 pi |F| rhoMax); oriented modes turn their in-plane direction t by
//    at most |u| turn / |u_t| and b = n x t by that plus the turn, so 2 pi |F| rhoMax (2 |u| /
//    |u_t| + 1);
// plus a cut (a kernel whose distance crosses r appears or vanishes: 0.05 K |w|) and rounding:
// float offsets err by e = (|p| + 2r) 2^-22, and the float normal, frame and directions by a few
// 1e-7 relative, i.e. K |w| ((2 pi |F| + 2 pi a^2 r) e + 2 pi |F| r 1e-6 + 2^-20) per kernel.
struct StepBound {
    double gradient = 0.0, cut = 0.0, rounding = 0.0;
    double total() const { return gradient + cut + rounding; }
};

StepBound stepBound(const GaborParams& p, bool frameFree, double r,
                    const std::vector<Impulse3D>& impulses, glm::dvec3 p0, glm::dvec3 p1,
                    double turn, double minTangential) {
    const double a2 = p.a * p.a;
    const double e = (std::max({std::abs(p0.x), std::abs(p0.y), std::abs(p0.z)}) + 2.0 * r) *
                     0x1p-22;
    const double dp = glm::length(p1 - p0);
    const double u = glm::length(kField);
    StepBound b;
    for (const Impulse3D& imp : impulses) {
        const double rhoMin = distanceToSegment(imp.position, p0, p1);
        if (rhoMin > r + e) continue;
        const double rhoMax =
            std::min(r, std::max(glm::length(imp.position - p0), glm::length(imp.position - p1)));
        const double kw = p.K * std::abs(imp.weight);
        const double f = imp.magnitude;
        const double normalRate =
            frameFree ? 1.0 + 2.0 * kPi * f * rhoMax
                      : 2.0 * kPi * f * rhoMax * (2.0 * u / minTangential + 1.0);
        b.gradient += kw * std::exp(-kPi * a2 * rhoMin * rhoMin) *
                      (dp * (2.0 * kPi * a2 * rhoMax + 2.0 * kPi * f) + turn * normalRate);
        if (std::max(glm::length(imp.position - p0), glm::length(imp.position - p1)) >= r - e) {
            b.cut += kw * std::exp(-kPi * a2 * (r - e) * (r - e));
        }
        const double phaseError = (2.0 * kPi * f + 2.0 * kPi * a2 * r) * e + 2.0 * kPi * f * r * 1e-6;
        b.rounding += 2.0 * kw * (phaseError + 0x1p-20);
    }
    return b;
}

double angleBetween(glm::dvec3 a, glm::dvec3 b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// Six samples h = 1e-4 r apart along a great circle of a sphere, the pole between samples 2 and
// 3; two checks as in 2D (continuity_test): each step within its bound, and the step across the
// pole matching its neighbours (half a third difference, ~1e-12 for a smooth function) up to
// rounding and the cuts in those steps. A frame-dependent orientation would jump by O(sigma)
// at the pole, where the bounds are ~1e-2 sigma (steps) and ~1e-3 sigma (second difference).
TEST(SurfaceContinuity, NoJumpAcrossSpherePoles) {
    const glm::dvec3 centre(31.3, -17.9, 12.4);
    for (SurfaceMode mode : kSurfaceModes) {
        const GaborParams p = surfaceParams(mode);
        const SurfaceNoise noise(p);
        const bool frameFree = !noise.usesDirection();
        const double r = noise.radius();
        const double sigma = std::sqrt(analyticSurfaceVariance(p));
        const double h = 1e-4 * r;
        double worstStep = 0.0, worstSecond = 0.0;
        int sequences = 0;
        for (double R : {2.0 * r, 20.0 * r}) {
            for (double pole : {1.0, -1.0}) {
                for (double azimuth : {0.3, 1.9, 4.0}) {
                    const glm::dvec3 axis = pole * glm::dvec3(0.0, 0.0, 1.0);
                    const glm::dvec3 side(std::cos(azimuth), std::sin(azimuth), 0.0);
                    std::array<glm::dvec3, 6> x, n;
                    std::array<float, 6> v;
                    for (int j = 0; j < 6; ++j) {
                        const double theta = (j - 2.5) * h / R;
                        n[j] = std::cos(theta) * axis + std::sin(theta) * side;
                        x[j] = centre + R * n[j];
                        v[j] = noise.evaluate(
                            {glm::vec3(x[j]), glm::vec3(n[j]), glm::vec3(kField)});
                    }
                    const std::vector<Impulse3D> impulses = impulsesAround(noise, x[2], 2);
                    std::array<StepBound, 5> bound;
                    std::array<double, 5> delta;
                    for (int j = 0; j < 5; ++j) {
                        const double minT =
                            0.99 * std::min(tangential(kField, n[j]), tangential(kField, n[j + 1]));
                        bound[j] = stepBound(p, frameFree, r, impulses, x[j], x[j + 1],
                                             angleBetween(n[j], n[j + 1]), minT);
                        delta[j] = static_cast<double>(v[j + 1]) - v[j];
                        EXPECT_LE(std::abs(delta[j]), bound[j].total())
                            << modeName(mode) << " R " << R / r << " r, pole " << pole
                            << ", step " << j;
                        worstStep = std::max(worstStep, std::abs(delta[j]) / bound[j].total());
                    }
                    const double second = std::abs(delta[2] - 0.5 * (delta[1] + delta[3]));
                    const double allowed = 4.0 * bound[2].rounding + bound[1].cut + bound[2].cut +
                                           bound[3].cut;
                    EXPECT_LE(second, allowed) << modeName(mode) << " R " << R / r << " r, pole "
                                               << pole << ", azimuth " << azimuth;
                    worstSecond = std::max(worstSecond, second / allowed);
                    ++sequences;
                }
            }
        }
        std::printf("  %s: %d sequences across poles, worst |step| / bound %.3f, worst second "
                    "difference / allowance %.3f (sigma %.3f)\n",
                    modeName(mode).c_str(), sequences, worstStep, worstSecond, sigma);
    }
}

// A cube of half-side 2r; two of its edges, three points on each. On each face the samples
// approach the edge in steps of h = 1e-4 r with that face's constant normal; then the two faces'
// values at the edge point, which differ by at most the bound of a 90 degree turn of the normal.
TEST(SurfaceContinuity, CubeEdgesAreCreasesNotSeams) {
    const glm::dvec3 centre(-23.1, 41.7, 5.3);
    struct Edge {
        glm::dvec3 n1, n2, along;
    };
    const Edge edges[] = {{{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, -1, 0}, {0, 0, -1}, {1, 0, 0}}};
    for (SurfaceMode mode : kSurfaceModes) {
        const GaborParams p = surfaceParams(mode);
        const SurfaceNoise noise(p);
        const bool frameFree = !noise.usesDirection();
        const double r = noise.radius(), H = 2.0 * r, h = 1e-4 * r;
        double worstStep = 0.0, worstCrease = 0.0, meanCrease = 0.0;
        int creases = 0;
        for (const Edge& edge : edges) {
            for (double s : {-1.3, 0.2, 1.1}) {
                const glm::dvec3 e = centre + H * (edge.n1 + edge.n2) + s * r * edge.along;
                const std::vector<Impulse3D> impulses = impulsesAround(noise, e, 2);
                std::array<float, 2> atEdge{};
                for (int face = 0; face < 2; ++face) {
                    const glm::dvec3 n = face == 0 ? edge.n1 : edge.n2;
                    const glm::dvec3 inward = face == 0 ? -edge.n2 : -edge.n1;  // along the face
                    float previous = 0.0f;
                    for (int j = 0; j <= 5; ++j) {
                        const glm::dvec3 x = e + (5 - j) * h * inward;
                        const float v =
                            noise.evaluate({glm::vec3(x), glm::vec3(n), glm::vec3(kField)});
                        if (j > 0) {
                            const StepBound b =
                                stepBound(p, frameFree, r, impulses, x + h * inward, x, 0.0,
                                          tangential(kField, n));
                            EXPECT_LE(std::abs(v - previous), b.total())
                                << modeName(mode) << " face " << face << " step " << j;
                            worstStep = std::max(worstStep, std::abs(v - previous) / b.total());
                        }
                        previous = v;
                    }
                    atEdge[face] = previous;
                }
                // The normal turns by pi / 2 about the edge from n1 to n2.
                const double minT = minTangentialAlong(edge.n1, edge.n2);
                const StepBound crease =
                    stepBound(p, frameFree, r, impulses, e, e, kPi / 2.0, minT);
                const double jump = std::abs(static_cast<double>(atEdge[1]) - atEdge[0]);
                EXPECT_LE(jump, crease.gradient + crease.rounding) << modeName(mode);
                worstCrease = std::max(worstCrease, jump / (crease.gradient + crease.rounding));
                meanCrease += jump;
                ++creases;
            }
        }
        std::printf("  %s: worst |step| / bound on the faces %.3f; crease jump mean %.3f sigma, "
                    "worst / bound %.3f\n",
                    modeName(mode).c_str(), worstStep,
                    meanCrease / creases / std::sqrt(analyticSurfaceVariance(p)), worstCrease);
    }
    // Sliced noise is the solid noise at the point: the same value from either face's normal.
    for (NoiseType type : kSolidTypes) {
        const SolidNoise noise(solidParams(type));
        const double r = noise.radius();
        for (double s : {-1.3, 0.2, 1.1}) {
            const glm::dvec3 e =
                centre + 2.0 * r * glm::dvec3(1.0, 0.0, 1.0) + s * r * glm::dvec3(0, 1, 0);
            const glm::vec3 zero(0.0f);
            const float a =
                noise.evaluateSliced({glm::vec3(e), glm::vec3(0, 0, 1), zero}, zero, zero);
            const float b =
                noise.evaluateSliced({glm::vec3(e), glm::vec3(1, 0, 0), zero}, zero, zero);
            EXPECT_EQ(a, b) << toString(type);
            EXPECT_EQ(a, noise.evaluate(glm::vec3(e)));
        }
    }
}

// Filtered values along the same great circles, computed three ways: with a caller frame built
// from "up" x n (which turns around at the pole: its t flips between the two sides), with the
// evaluator's own frame (tangentFrame(n), which flips where n.z changes sign: the equator), and
// with a frame that is smooth along the path. All three agree to float rounding (1e-4 sigma)
// at every sample, so neither flip can leave a seam.
TEST(SurfaceContinuity, FilteredValuesIgnoreFrameFlipsAtPolesAndEquator) {
    const glm::dvec3 centre(31.3, -17.9, 12.4);
    for (SurfaceMode mode : kSurfaceModes) {
        const GaborParams p = surfaceParams(mode);
        const SurfaceNoise noise(p);
        const double r = noise.radius(), R = 5.0 * r, h = 1e-4 * r;
        const double sigma = std::sqrt(analyticSurfaceVariance(p));
        const glm::vec3 dpdx(0.3f * r, 0.1f * r, 0.05f * r), dpdy(-0.05f * r, 0.2f * r, 0.1f * r);
        double worst = 0.0;
        for (double azimuth : {0.3, 1.9, 4.0}) {
            const glm::dvec3 side(std::cos(azimuth), std::sin(azimuth), 0.0);
            // Perpendicular to the great circle's plane: tangent all along the path.
            const glm::dvec3 smoothT(-std::sin(azimuth), std::cos(azimuth), 0.0);
            for (double at : {0.0, kPi / 2.0, kPi}) {  // north pole, equator, south pole
                for (int j = 0; j < 6; ++j) {
                    const double theta = at + (j - 2.5) * h / R;
                    const glm::dvec3 n =
                        std::cos(theta) * glm::dvec3(0, 0, 1) + std::sin(theta) * side;
                    const SurfacePoint s{glm::vec3(centre + R * n), glm::vec3(n),
                                         glm::vec3(kField)};
                    const float own = noise.evaluateFiltered(s, dpdx, dpdy);
                    TangentFrame smooth{glm::vec3(smoothT), glm::vec3(glm::cross(n, smoothT))};
                    const glm::dvec3 upT = glm::cross(glm::dvec3(0, 0, 1), n);
                    const double upLength = glm::length(upT);
                    const float viaSmooth =
                        noise.evaluateFiltered(s, smooth, tangentJacobian(smooth, dpdx, dpdy));
                    worst = std::max(worst, std::abs(double(own) - viaSmooth) / sigma);
                    if (upLength > 1e-9) {
                        const glm::dvec3 t = upT / upLength;
                        TangentFrame up{glm::vec3(t), glm::vec3(glm::cross(n, t))};
                        const float viaUp =
                            noise.evaluateFiltered(s, up, tangentJacobian(up, dpdx, dpdy));
                        worst = std::max(worst, std::abs(double(viaUp) - viaSmooth) / sigma);
                    }
                }
            }
        }
        std::printf("  %s: worst disagreement between frames %.2g sigma\n", modeName(mode).c_str(),
                    worst);
        EXPECT_LT(worst, 1e-4) << modeName(mode);
    }
}

}  // namespace
}  // namespace gabor::test
