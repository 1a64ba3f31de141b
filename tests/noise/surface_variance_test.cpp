// Variance of surface, sliced and solid noise measured over many points against the closed
// forms (analyticSurfaceVariance, analyticSlicedVariance, analyticSolidVariance), unfiltered and
// filtered. Points lie at least twice the kernels' reach apart, so the samples are independent;
// the standard error of a variance over N of them is sigma^2 sqrt((2 + excess kurtosis) / N),
// about 1% for the N used here, and the closed forms ignore the 5% cut (which removes 0.7% of
// a 3D kernel's energy). A 5% tolerance is then 4 to 5 standard errors, while a wrong density,
// weight factor (E[s^2] = 2/3) or h integral moves the ratio by 30% or more.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/glm.hpp>

#include "gabor/solid_noise.h"
#include "gabor/statistics.h"
#include "gabor/surface_noise.h"
#include "surface_test_util.h"

namespace gabor::test {
namespace {

struct Accumulator {
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    void add(double v) {
        sum += v;
        sum2 += v * v;
        ++n;
    }
    double variance() const { return sum2 / n - (sum / n) * (sum / n); }
};

const glm::dvec3 kNormal = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
const glm::dvec3 kField(1.0, 0.2, 0.0);
const glm::dvec3 kOrigin(13.7, -41.2, 7.9);

// Variance of value(x) over an n x n grid of points x of the plane of f, `spacing` apart.
template <class Value>
double planeGridVariance(const PlaneBasis& f, double spacing, int n, Value&& value) {
    Accumulator acc;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            acc.add(value(kOrigin + spacing * (double(i) * f.t + double(j) * f.b)));
        }
    }
    return acc.variance();
}

TEST(SurfaceVariance, UnfilteredOnAPlaneMatchesTheClosedForm) {
    for (SurfaceMode mode : kSurfaceModes) {
        const GaborParams p = surfaceParams(mode);
        const SurfaceNoise noise(p);
        const PlaneBasis f = planeBasis(kNormal, glm::dvec3(0.6, 0.8, 0.0));
        const double variance = planeGridVariance(f, 2.0 * noise.radius(), 160, [&](glm::dvec3 x) {
            return noise.evaluate({glm::vec3(x), glm::vec3(f.n), glm::vec3(kField)});
        });
        const double analytic = analyticSurfaceVariance(p);
        std::printf("  surface %s: measured / analytic = %.4f\n", modeName(mode).c_str(),
                    variance / analytic);
        EXPECT_NEAR(variance / analytic, 1.0, 0.05) << modeName(mode);
    }
}

TEST(SurfaceVariance, FilteredOnAPlaneMatchesTheClosedForm) {
    for (SurfaceMode mode : kSurfaceModes) {
        const GaborParams p = surfaceParams(mode);
        const SurfaceNoise noise(p);
        const double r = noise.radius();
        const PlaneBasis f = planeBasis(kNormal, glm::dvec3(0.6, 0.8, 0.0));
        // A footprint stretched 3:1 at 40 degrees in the plane, with normal components that the
        // projection must drop.
        glm::dvec3 dpdx, dpdy;
        footprint(f, 0.5 * r, 0.15 * r, 0.7, dpdx, dpdy);
        dpdx += 0.2 * r * f.n;
        dpdy -= 0.1 * r * f.n;
        const double analytic = analyticSurfaceVariance(p, f.n, kField, dpdx, dpdy);
        ASSERT_LT(analytic, 0.8 * analyticSurfaceVariance(p)) << "the footprint must matter";
        const double variance = planeGridVariance(f, 3.0 * r, 120, [&](glm::dvec3 x) {
            return noise.evaluateFiltered({glm::vec3(x), glm::vec3(f.n), glm::vec3(kField)},
                                          glm::vec3(dpdx), glm::vec3(dpdy));
        });
        std::printf("  filtered surface %s: measured / analytic = %.4f\n", modeName(mode).c_str(),
                    variance / analytic);
        EXPECT_NEAR(variance / analytic, 1.0, 0.05) << modeName(mode);
    }
}

TEST(SlicedVariance, OnAPlaneMatchesTheClosedForm) {
    for (NoiseType type : kSolidTypes) {
        const SolidParams sp = solidParams(type);
        const SolidNoise noise(sp);
        const double r = noise.radius();
        const PlaneBasis f = planeBasis(kNormal, glm::dvec3(0.6, 0.8, 0.0));
        // Unfiltered (the solid noise restricted to the plane) and through the tangent-plane
        // filter, whose kernels carry the weight in h and the phase 2 pi F_n h.
        glm::dvec3 dpdx, dpdy;
        footprint(f, 0.6 * r, 0.2 * r, 1.1, dpdx, dpdy);
        const double unfiltered = analyticSlicedVariance(sp, f.n, glm::dvec3(0.0), glm::dvec3(0.0));
        ASSERT_NEAR(unfiltered / analyticSolidVariance(sp), 1.0, 1e-6);
        const double filtered = analyticSlicedVariance(sp, f.n, dpdx, dpdy);
        ASSERT_LT(filtered, 0.8 * unfiltered) << "the footprint must matter";
        auto sliced = [&](glm::dvec3 dx, glm::dvec3 dy) {
            return planeGridVariance(f, 3.0 * r, 160, [&](glm::dvec3 x) {
                const SurfacePoint pt{glm::vec3(x), glm::vec3(f.n), glm::vec3(0.0f)};
                return noise.evaluateSliced(pt, glm::vec3(dx), glm::vec3(dy));
            });
        };
        const double plain = sliced(glm::dvec3(0.0), glm::dvec3(0.0));
        const double blurred = sliced(dpdx, dpdy);
        std::printf("  sliced %s: measured / analytic = %.4f unfiltered, %.4f filtered\n",
                    std::string(toString(type)).c_str(), plain / unfiltered, blurred / filtered);
        EXPECT_NEAR(plain / unfiltered, 1.0, 0.05) << toString(type);
        EXPECT_NEAR(blurred / filtered, 1.0, 0.05) << toString(type);
    }
}

TEST(SolidVariance, InAVolumeMatchesTheClosedForm) {
    for (NoiseType type : kSolidTypes) {
        const SolidParams sp = solidParams(type);
        const SolidNoise noise(sp);
        const double spacing = 2.0 * noise.radius();
        Accumulator acc;
        for (int k = 0; k < 30; ++k) {
            for (int j = 0; j < 30; ++j) {
                for (int i = 0; i < 30; ++i) {
                    acc.add(noise.evaluate(glm::vec3(kOrigin + spacing * glm::dvec3(i, j, k))));
                }
            }
        }
        const double analytic = analyticSolidVariance(sp);
        std::printf("  solid %s: measured / analytic = %.4f\n", std::string(toString(type)).c_str(),
                    acc.variance() / analytic);
        EXPECT_NEAR(acc.variance() / analytic, 1.0, 0.05) << toString(type);
    }
}

// The closed forms themselves: surface noise is 2D noise of density lambda_3 / (a sqrt 2), and
// solid noise's variance is the 3D integral of a kernel squared, checked here by quadrature.
TEST(SurfaceVariance, ClosedFormsAgreeWithDirectIntegration) {
    for (SurfaceMode mode : kSurfaceModes) {
        const GaborParams p = surfaceParams(mode);
        const double r = kernelRadius(p.a);
        const double lambda3 = p.impulsesPerKernel / (4.0 / 3.0 * std::numbers::pi * r * r * r);
        const double es2 = mode == SurfaceMode::Isotropic || mode == SurfaceMode::BandLimitedFull
                               ? 2.0 / 3.0
                               : 1.0;
        const double expected =
            lambda3 / (p.a * std::sqrt(2.0)) * es2 / impulseDensity(p) * analyticVariance(p);
        EXPECT_NEAR(analyticSurfaceVariance(p) / expected, 1.0, 1e-12) << modeName(mode);
        // Zero footprint: the filtered closed form is the unfiltered one.
        EXPECT_NEAR(analyticSurfaceVariance(p, kNormal, kField, glm::dvec3(0.0), glm::dvec3(0.0)) /
                        analyticSurfaceVariance(p),
                    1.0, 1e-9)
            << modeName(mode);
    }
    for (NoiseType type : kSolidTypes) {
        const SolidParams sp = solidParams(type);
        const GaborParams& p = sp.noise;
        // lambda E[w^2] E_F int K^2 exp(-2 pi a^2 |d|^2) cos^2(2 pi F.d) d^3d, with the
        // F-average of cos^2 done by its closed form in |F| and the radial integral by Simpson
        // (d along F, then the transverse Gaussian integrates to 1 / (2 a^2)).
        const double a2 = p.a * p.a;
        const int steps = 4000;
        const double L = 6.0 / p.a, h = 2.0 * L / steps;
        const double f0 = type == NoiseType::BandLimited ? 0.5 * (p.F0Min + p.F0Max) : p.F0;
        auto line = [&](double F) {
            double sum = 0.0;
            for (int k = 0; k <= steps; ++k) {
                const double x = -L + k * h;
                const double c = std::cos(kTwoPi * F * x);
                const double w = k == 0 || k == steps ? 1.0 : (k % 2 ? 4.0 : 2.0);
                sum += w * std::exp(-2.0 * std::numbers::pi * a2 * x * x) * c * c;
            }
            return sum * h / 3.0 / (2.0 * a2);
        };
        double integral = 0.0;
        if (type == NoiseType::BandLimited) {
            const int nodes = 64;
            for (int q = 0; q < nodes; ++q) {
                integral += line(p.F0Min + (q + 0.5) * (p.F0Max - p.F0Min) / nodes) / nodes;
            }
        } else {
            integral = line(f0);
        }
        const double r = kernelRadius(p.a);
        const double lambda3 = p.impulsesPerKernel / (4.0 / 3.0 * std::numbers::pi * r * r * r);
        EXPECT_NEAR(analyticSolidVariance(sp) / (lambda3 / 3.0 * p.K * p.K * integral), 1.0, 1e-4)
            << toString(type);
    }
}

}  // namespace
}  // namespace gabor::test
