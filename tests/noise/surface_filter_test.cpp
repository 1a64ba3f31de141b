// Filtered surface and sliced noise: the limits (zero, tiny and huge footprints, bad input),
// invariance under the caller's choice of tangent frame, and a Monte Carlo average of the
// unfiltered noise over the footprint in the plane.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "gabor/solid_noise.h"
#include "gabor/statistics.h"
#include "gabor/surface_noise.h"
#include "surface_test_util.h"

namespace gabor::test {
namespace {

const glm::dvec3 kField(1.0, 0.2, 0.0);

glm::dvec3 randomUnit(std::mt19937& rng) {
    std::normal_distribution<double> normal;
    return glm::normalize(glm::dvec3(normal(rng), normal(rng), normal(rng)));
}

SurfacePoint point(glm::dvec3 p, glm::dvec3 n, glm::dvec3 field = kField) {
    return {glm::vec3(p), glm::vec3(n), glm::vec3(field)};
}

TEST(SurfaceFilter, ZeroFootprintIsExactlyTheUnfilteredNoise) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> pos(-400.0, 400.0);
    for (SurfaceMode mode : kSurfaceModes) {
        const SurfaceNoise noise(surfaceParams(mode));
        for (int i = 0; i < 100; ++i) {
            const SurfacePoint s = point(glm::dvec3(pos(rng), pos(rng), pos(rng)), randomUnit(rng));
            const float v = noise.evaluate(s);
            ASSERT_EQ(noise.evaluateFiltered(s, glm::vec3(0.0f), glm::vec3(0.0f)), v);
            FilterOptions none;
            none.sigmaPixels = 0.0;
            ASSERT_EQ(
                noise.evaluateFiltered(s, glm::vec3(3.0f), glm::vec3(1.0f, -2.0f, 0.5f), none), v);
        }
    }
    for (NoiseType type : kSolidTypes) {
        const SolidNoise noise(solidParams(type));
        for (int i = 0; i < 100; ++i) {
            const SurfacePoint s = point(glm::dvec3(pos(rng), pos(rng), pos(rng)), randomUnit(rng));
            ASSERT_EQ(noise.evaluateSliced(s, glm::vec3(0.0f), glm::vec3(0.0f)),
                      noise.evaluate(s.p));
        }
    }
}

// With a footprint of 1e-4 noise units the filtered kernels are the unfiltered ones to 1e-8, so
// the filtered sum, which splits each offset into (d_t, h) and takes the sliced kernels' phase
// 2 pi F_n h apart, must reproduce the unfiltered 3D formulas to float rounding (the cuts agree
// too: the filtered one is pi a^2 (|d_t|^2 + h^2) < -ln 0.05).
TEST(SurfaceFilter, TinyFootprintTendsToTheUnfilteredNoise) {
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> pos(-400.0, 400.0);
    forEachSurfaceAndSolidNoise([&](const auto& noise, double sigma, const std::string& name) {
        double worst = 0.0;
        for (int i = 0; i < 200; ++i) {
            const SurfacePoint s = point(glm::dvec3(pos(rng), pos(rng), pos(rng)), randomUnit(rng));
            FilterStats stats;
            const float v = filteredAt(noise, s, glm::vec3(1e-4f, 0.0f, 3e-5f),
                                       glm::vec3(0.0f, 5e-5f, 0.0f), FilterOptions{}, &stats);
            ASSERT_EQ(stats.mode, FootprintFilter::Mode::Filtered) << name;
            worst = std::max(worst, std::abs(double(v) - unfilteredScalarAt(noise, s)));
        }
        EXPECT_LT(worst, 1e-4 * sigma) << name;
    });
}

TEST(SurfaceFilter, BadInputGivesTheMean) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const glm::vec3 p(12.5f, -3.0f, 40.0f), n(0.0f, 0.6f, 0.8f), dx(0.5f, 0.0f, 0.0f);
    for (SurfaceMode mode : kSurfaceModes) {
        const SurfaceNoise noise(surfaceParams(mode));
        const SurfacePoint good{p, n, glm::vec3(kField)};
        ASSERT_NE(noise.evaluate(good), 0.0f);
        for (float bad : {nan, inf, -inf}) {
            for (int c = 0; c < 3; ++c) {
                SurfacePoint s = good;
                s.p[c] = bad;
                EXPECT_EQ(noise.evaluate(s), 0.0f);
                EXPECT_EQ(noise.evaluateFiltered(s, dx, dx), 0.0f);
                s = good;
                s.n[c] = bad;
                EXPECT_EQ(noise.evaluate(s), 0.0f);
                EXPECT_EQ(noise.evaluateFiltered(s, dx, dx), 0.0f);
                glm::vec3 d = dx;
                d[c] = bad;
                EXPECT_EQ(noise.evaluateFiltered(good, d, dx), 0.0f);
                s = good;
                s.direction[c] = bad;
                // The field is read only by oriented modes.
                if (noise.usesDirection()) {
                    EXPECT_EQ(noise.evaluate(s), 0.0f) << modeName(mode);
                } else {
                    EXPECT_EQ(noise.evaluate(s), noise.evaluate(good)) << modeName(mode);
                }
            }
        }
        EXPECT_EQ(noise.evaluate({p, glm::vec3(0.0f), glm::vec3(kField)}), 0.0f);
        EXPECT_EQ(noise.evaluate({glm::vec3(1e30f), n, glm::vec3(kField)}), 0.0f);
        const SurfacePoint parallel{p, n, 3.0f * n};
        EXPECT_EQ(noise.evaluate(parallel) == 0.0f, noise.usesDirection()) << modeName(mode);
        EXPECT_EQ(validateSurfacePoint(parallel, noise.usesDirection()).empty(),
                  !noise.usesDirection());
    }
    const SolidNoise solid(solidParams(NoiseType::Isotropic));
    EXPECT_EQ(solid.evaluate(glm::vec3(nan, 1.0f, 2.0f)), 0.0f);
    EXPECT_EQ(solid.evaluate(glm::vec3(1.0f, inf, 2.0f)), 0.0f);
    EXPECT_EQ(solid.evaluateSliced({p, glm::vec3(0.0f), glm::vec3(0.0f)}, dx, dx), 0.0f);
    EXPECT_EQ(solid.evaluateSliced({p, n, glm::vec3(0.0f)}, glm::vec3(inf), dx), 0.0f);
    EXPECT_EQ(
        analyticSlicedVariance(solid.params(), glm::dvec3(nan), glm::dvec3(0.0), glm::dvec3(0.0)),
        0.0);
    EXPECT_EQ(
        analyticSurfaceVariance(surfaceParams(SurfaceMode::Isotropic), glm::dvec3(0.0, 0.0, 1.0),
                                kField, glm::dvec3(inf), glm::dvec3(0.0)),
        0.0);
}

TEST(SurfaceFilter, ValidationMessagesNameTheField) {
    const glm::vec3 p(1.0f), n(0.0f, 0.0f, 1.0f);
    EXPECT_EQ(validateSurfacePoint({p, n, glm::vec3(0.0f)}, false), "");
    EXPECT_EQ(validateSurfacePoint({p, n, glm::vec3(1.0f, 0.0f, 0.0f)}, true), "");
    EXPECT_EQ(validateSurfacePoint({p, glm::vec3(0.0f), glm::vec3(0.0f)}, false),
              "normal = (0, 0, 0): must be finite and non-zero");
    EXPECT_EQ(validateSurfacePoint(
                  {glm::vec3(std::numeric_limits<float>::infinity()), n, glm::vec3(0.0f)}, false),
              "position = (inf, inf, inf): must be finite");
    EXPECT_EQ(validateSurfacePoint({p, n, glm::vec3(0.0f)}, true),
              "direction = (0, 0, 0): must be finite and non-zero");
    EXPECT_EQ(validateSurfacePoint({p, n, glm::vec3(0.0f, 0.0f, -2.0f)}, true),
              "direction = (0, 0, -2): is parallel to the normal, so it gives no direction in "
              "the tangent plane");
    for (const std::string& message :
         {validateSurfacePoint({p, glm::vec3(0.0f), glm::vec3(0.0f)}, false),
          validateSurfacePoint({p, n, glm::vec3(0.0f, 0.0f, -2.0f)}, true)}) {
        EXPECT_EQ(message.find('\n'), std::string::npos);
    }
}

TEST(SurfaceFilter, HugeFootprintReturnsTheMeanWithoutVisitingCells) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(0.2, 0.9, -0.3));
    const PlaneBasis f = planeBasis(n, glm::dvec3(1.0, 0.0, 0.0));
    for (SurfaceMode mode : kSurfaceModes) {
        const SurfaceNoise noise(surfaceParams(mode));
        const double r = noise.radius();
        glm::dvec3 dx, dy;
        footprint(f, 200.0 * r, 30.0 * r, 0.7, dx, dy);
        for (int i = 0; i < 10; ++i) {
            FilterStats stats;
            const SurfacePoint s = point(glm::dvec3(91.0 * i, 7.0 * i, -3.0 * i), n);
            const float v = noise.evaluateFiltered(s, glm::vec3(dx), glm::vec3(dy), {}, &stats);
            EXPECT_EQ(v, 0.0f);
            EXPECT_EQ(stats.mode, FootprintFilter::Mode::Mean) << modeName(mode);
            EXPECT_EQ(stats.cells, 0);
        }
        // What that leaves out is small: the filtered noise's deviation there.
        EXPECT_LT(std::sqrt(analyticSurfaceVariance(noise.params(), n, kField, dx, dy) /
                            analyticSurfaceVariance(noise.params())),
                  0.01);
    }
    for (NoiseType type : kSolidTypes) {
        const SolidNoise noise(solidParams(type));
        const double r = noise.radius();
        glm::dvec3 dx, dy;
        footprint(f, 300.0 * r, 200.0 * r, 0.7, dx, dy);
        FilterStats stats;
        EXPECT_EQ(noise.evaluateSliced(point(glm::dvec3(5.0, 6.0, 7.0), n), glm::vec3(dx),
                                       glm::vec3(dy), {}, &stats),
                  0.0f);
        EXPECT_EQ(stats.mode, FootprintFilter::Mode::Mean) << toString(type);
        EXPECT_EQ(stats.cells, 0);
    }
}

// Rotating (or mirroring) the caller's tangent frame about n changes M to R M and every in-plane
// coordinate by R; the filtered value must not change beyond float rounding. Rounding: each of
// the ~100 kernels' offsets and phases moves by ~1e-6 relative, so the sum by ~1e-5 K; the
// tolerance is 1e-4 sigma (sigma ~ 1), while a frame-dependent orientation would change the
// value by O(sigma). 60 points each; surface noise is tried in 4 frames per point (the fourth
// mirrored), sliced solid noise in one.
TEST(SurfaceFilter, ResultDoesNotDependOnTheTangentFrame) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> pos(-300.0, 300.0), angle(0.0, kTwoPi), unit(0.0, 1.0);
    forEachSurfaceAndSolidNoise([&](const auto& noise, double sigma, const std::string& name) {
        const double r = noise.radius();
        double worst = 0.0;
        for (int i = 0; i < 60; ++i) {
            const glm::dvec3 n = randomUnit(rng);
            const PlaneBasis f = planeBasis(n, randomUnit(rng));
            glm::dvec3 dx, dy;
            footprint(f, r * (0.05 + unit(rng)), r * 0.3 * unit(rng), angle(rng), dx, dy);
            const SurfacePoint s = point(glm::dvec3(pos(rng), pos(rng), pos(rng)), n);
            const float reference = filteredAt(noise, s, glm::vec3(dx), glm::vec3(dy));
            for (int k = 0; k < (kIsSurface<decltype(noise)> ? 4 : 1); ++k) {
                const double phi = angle(rng);
                const double mirror = k == 3 ? -1.0 : 1.0;  // a left-handed frame too
                TangentFrame frame;
                frame.t = glm::vec3(std::cos(phi) * f.t + std::sin(phi) * f.b);
                frame.b = glm::vec3(mirror * (-std::sin(phi) * f.t + std::cos(phi) * f.b));
                const glm::mat2 M = tangentJacobian(frame, glm::vec3(dx), glm::vec3(dy));
                const float v = filteredAt(noise, s, frame, M);
                worst = std::max(worst, std::abs(double(v) - reference) / sigma);
            }
        }
        std::printf("  %s: worst frame dependence %.2g sigma\n", name.c_str(), worst);
        EXPECT_LT(worst, 1e-4) << name;
    });
}

// The whole filtered sum against an independent one in double: every impulse of a wide box of
// cells, its kernel filtered by gabor::filterKernel in an independent frame, times
// exp(-pi a^2 h^2) (and, sliced, the phase 2 pi F_n h), with the evaluators' cuts (relative:
// pi a^2 h^2 + pi d^T Q d < -ln 0.05; absolute: the kernel's envelope >= 0.01 K). Footprints
// from round to grazing (60:1, tilted out of every axis) exercise the support walk, which must
// not miss a cell: a missed kernel would show as a difference of 0.01 to 1 K. Agreement within
// 1e-4 sigma (float rounding; a kernel within rounding of a cut could flip, which these points
// do not have).
double independentFiltered(const GaborParams& gp, bool sliced, bool frameFree, double K,
                           const std::vector<Impulse3D>& impulses, glm::dvec3 p,
                           const PlaneBasis& f, glm::dvec3 dx, glm::dvec3 dy) {
    const double a = gp.a, sigmaP = 0.5;
    const glm::dmat2 M(glm::dot(dx, f.t), glm::dot(dx, f.b), glm::dot(dy, f.t), glm::dot(dy, f.b));
    const glm::dmat2 S = footprintCovariance(M, sigmaP);
    double sum = 0.0;
    for (const Impulse3D& imp : impulses) {
        const glm::dvec3 d = p - imp.position;
        const glm::dvec2 dt(glm::dot(d, f.t), glm::dot(d, f.b));
        const double h = glm::dot(d, f.n);
        glm::dvec2 F;
        double amp = imp.weight, phase0 = 0.0;
        if (sliced) {
            const glm::dvec3 F3 = imp.magnitude * imp.direction;
            F = glm::dvec2(glm::dot(F3, f.t), glm::dot(F3, f.b));
            phase0 = kTwoPi * glm::dot(F3, f.n) * h;
        } else if (frameFree) {
            const glm::dvec2 vt(glm::dot(imp.direction, f.t), glm::dot(imp.direction, f.b));
            const double sv = glm::length(vt);
            if (sv == 0.0) continue;
            F = imp.magnitude * vt / sv;
            amp *= sv;
        } else {
            F = imp.magnitude * glm::dvec2(std::cos(imp.angle), std::sin(imp.angle));
        }
        const FilteredKernel k = filterKernel(K, a, F, S);
        const double eh = std::numbers::pi * a * a * h * h;
        const double u = std::numbers::pi * glm::dot(dt, k.envelope * dt);
        if (eh + u >= -std::log(0.05)) continue;
        if (k.amplitude * std::exp(-eh - u) < 0.01 * std::abs(K)) continue;
        sum += amp * k.amplitude * std::exp(-eh - u) *
               std::cos(kTwoPi * glm::dot(k.frequency, dt) + phase0);
    }
    return sum;
}

TEST(SurfaceFilter, MatchesAnIndependentSumOfFilteredKernels) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> pos(-500.0, 500.0), angle(0.0, kTwoPi);
    struct Shape {
        double s1, s2;
    };
    const Shape shapes[] = {{0.2, 0.2}, {0.7, 0.3}, {1.5, 0.1}, {3.0, 0.05}};
    double worst = 0.0;
    int cases = 0;
    forEachSurfaceAndSolidNoise([&](const auto& noise, double sigma, const std::string& name) {
        constexpr bool kSurface = kIsSurface<decltype(noise)>;
        const GaborParams& gp = gaborParams(noise);
        const double r = noise.radius();
        for (const Shape& shape : shapes) {
            const glm::dvec3 n = randomUnit(rng);
            // Surface noise in its own frame (t along the field), sliced noise in any.
            const PlaneBasis f = planeBasis(n, kSurface ? kField : randomUnit(rng));
            glm::dvec3 dx, dy;
            footprint(f, shape.s1 * r, shape.s2 * r, angle(rng), dx, dy);
            const glm::dvec3 p(pos(rng), pos(rng), pos(rng));
            FilterStats stats;
            const float v = filteredAt(noise, point(p, n), glm::vec3(dx), glm::vec3(dy),
                                       FilterOptions{}, &stats);
            if constexpr (kSurface) {
                if (stats.mode != FootprintFilter::Mode::Filtered) continue;
            } else {
                ASSERT_EQ(stats.mode, FootprintFilter::Mode::Filtered) << name;
            }
            const int reach = static_cast<int>(std::ceil(2.0 * shape.s1 + 1.0)) + 1;
            const double ref = independentFiltered(gp, !kSurface, frameFree(noise), gp.K,
                                                   impulsesAround(noise, p, reach), p, f, dx, dy);
            EXPECT_LT(std::abs(v - ref), 1e-4 * sigma)
                << name << " footprint " << shape.s1 << " x " << shape.s2 << ": " << v << " vs "
                << ref << " (" << stats.kernels << " kernels)";
            worst = std::max(worst, std::abs(v - ref) / sigma);
            ++cases;
        }
    });
    std::printf("  %d cases, worst difference %.2g sigma\n", cases, worst);
    EXPECT_GE(cases, 20);
}

// The filtered value is the footprint's Gaussian average of the unfiltered noise on the plane:
// 10^4 samples at p + sigma_p (dpdx sx + dpdy sy), sx, sy ~ N(0, 1), of an independent double
// reference built from cellImpulses(). The closed form filters the untruncated kernels, so both
// sides cut kernels only at 1e-5 of their peak (the reference at 1e-5 of K, the filter at 1e-5
// of each filtered kernel's peak): what either drops is < 1e-5 K per kernel, about 1e-4 over the
// ~450 kernels a sample sees, against a Monte Carlo standard error of ~5e-3. Asserted:
// agreement within 4 standard errors. The modes take turns with two footprints, one stretched
// 4:1 and one rank 1 (a line).
struct MonteCarloCase {
    double s1, s2, theta;
};
constexpr MonteCarloCase kCases[] = {{0.4, 0.1, 0.6}, {0.9, 0.0, 2.1}};
constexpr double kMonteCarloCut = 1e-5;

FilterOptions nearlyUntruncated() {
    FilterOptions o;
    o.relativeCut = kMonteCarloCut;
    o.minAmplitude = kMonteCarloCut;
    return o;
}

template <class Kernel>
void monteCarlo(double r, double a, const std::vector<Impulse3D>& impulses, glm::dvec3 p,
                glm::dvec3 dx, glm::dvec3 dy, double sigmaP, Kernel&& kernel, double& mean,
                double& se) {
    const double cut2 = -std::log(kMonteCarloCut) / (std::numbers::pi * a * a);
    // The impulses any sample can reach: samples stay within 6 sigma_p (|dx| + |dy|) of p.
    const double reach = std::sqrt(cut2) + 6.0 * sigmaP * (glm::length(dx) + glm::length(dy));
    if (reach > 5.0 * r) throw std::logic_error("monteCarlo: footprint beyond the gathered cells");
    std::vector<Impulse3D> near;
    for (const Impulse3D& imp : impulses) {
        if (glm::length(imp.position - p) < reach) near.push_back(imp);
    }
    std::mt19937 rng(99);
    std::normal_distribution<double> normal;
    const int n = 10000;
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < n; ++i) {
        const glm::dvec3 y = p + sigmaP * (normal(rng) * dx + normal(rng) * dy);
        double v = 0.0;
        for (const Impulse3D& imp : near) {
            const glm::dvec3 d = y - imp.position;
            if (glm::dot(d, d) < cut2) v += kernel(imp, y);
        }
        sum += v;
        sum2 += v * v;
    }
    mean = sum / n;
    se = std::sqrt((sum2 / n - mean * mean) / (n - 1));
}

TEST(SurfaceFilter, MatchesMonteCarloAverageOverTheFootprint) {
    const FilterOptions options = nearlyUntruncated();
    const glm::dvec3 n = glm::normalize(glm::dvec3(-0.4, 0.35, 0.85));
    const glm::dvec3 p(-133.0, 251.0, 77.0);
    int cases = 0;
    forEachSurfaceAndSolidNoise([&](const auto& noise, double, const std::string& name) {
        const double r = noise.radius();
        const PlaneBasis f = planeBasis(n, kField);  // t along the field, as SurfaceNoise's frame
        const std::vector<Impulse3D> impulses = impulsesAround(noise, p, 5);
        const MonteCarloCase& c = kCases[cases % 2];
        glm::dvec3 dx, dy;
        footprint(f, c.s1 * r, c.s2 * r, c.theta, dx, dy);
        double mean = 0.0, se = 0.0;
        monteCarlo(
            r, gaborParams(noise).a, impulses, p, dx, dy, options.sigmaPixels,
            [&](const Impulse3D& imp, glm::dvec3 y) { return kernelAt(noise, imp, y, f); }, mean,
            se);
        const float filtered =
            filteredAt(noise, point(p, n), glm::vec3(dx), glm::vec3(dy), options);
        EXPECT_LE(std::abs(filtered - mean), 4.0 * se)
            << name << " footprint " << c.s1 << ": filtered " << filtered << ", Monte Carlo "
            << mean << " +- " << se;
        ++cases;
    });
    EXPECT_EQ(cases, 7);
}

}  // namespace
}  // namespace gabor::test
