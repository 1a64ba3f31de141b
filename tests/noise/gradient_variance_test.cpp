// The closed-form covariance of the noise's gradient (gabor/gradient_statistics.h) against the
// sample covariance of computed gradients, unfiltered and filtered, 2D, surface and sliced.
//
// Points on a grid of spacing 2 r are nearly independent (the gradient's correlation falls as
// exp(-pi a^2 h^2 / 2), 0.002 at 2 r), so with N = 40000 points a variance's relative sampling
// error is about sqrt((2 + excess kurtosis) / N) = 0.8%; the truncation at 5% of the envelope
// removes 0.3 to 0.5% of the gradient's energy. The tolerance is the 3% (on the Frobenius
// norm of the difference, so a rotated or swapped covariance fails as well as a wrong scale).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "gabor/filter.h"
#include "gabor/gradient.h"
#include "gabor/gradient_statistics.h"
#include "gabor/noise.h"
#include "gabor/solid_noise.h"
#include "gabor/surface_noise.h"
#include "noise_test_util.h"
#include "surface_test_util.h"

namespace gabor::test {
namespace {

double frobenius(const glm::dmat3& m) {
    double s = 0.0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            s += m[c][r] * m[c][r];
    return std::sqrt(s);
}

glm::dmat3 embed(const glm::dmat2& m) {
    glm::dmat3 out(0.0);
    for (int c = 0; c < 2; ++c)
        for (int r = 0; r < 2; ++r)
            out[c][r] = m[c][r];
    return out;
}

// Sample covariance (about the known mean 0) of gradients.
struct CovarianceSum {
    glm::dmat3 sum{0.0};
    int n = 0;
    void add(glm::dvec3 g) {
        sum += glm::outerProduct(g, g);
        ++n;
    }
    glm::dmat3 covariance() const { return sum / double(n); }
};

void expectClose(const glm::dmat3& sample, const glm::dmat3& analytic, const std::string& name) {
    ASSERT_GT(frobenius(analytic), 0.0) << name;
    EXPECT_LT(frobenius(sample - analytic), 0.03 * frobenius(analytic))
        << name << ": trace sample " << (sample[0][0] + sample[1][1] + sample[2][2]) << " analytic "
        << (analytic[0][0] + analytic[1][1] + analytic[2][2]);
}

constexpr int kGridSide = 200;  // 40000 points

// Both windows: the smooth one's covariance comes from its tabulated radial moments.
TEST(GradientVariance, TwoDimensionalUnfilteredAndFilteredMatchTheClosedForm) {
    for (Window window : {Window::Truncated, Window::Smooth})
        for (NoiseType mode :
             {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
            GaborParams p = modeParams(mode);
            p.window = window;
            const GaborNoise noise(p);
            const double r = noise.radius();
            const glm::dmat2 footprints[] = {glm::dmat2(0.0),
                                             glm::dmat2(0.3 * r, 0.0, 0.0, 0.3 * r),
                                             glm::dmat2(0.5 * r, 0.2 * r, -0.05 * r, 0.12 * r)};
            for (const glm::dmat2& J : footprints) {
                const FootprintFilter fp(noise, J);
                CovarianceSum c;
                for (int j = 0; j < kGridSide; ++j) {
                    for (int i = 0; i < kGridSide; ++i) {
                        const glm::vec2 x(static_cast<float>((i - kGridSide / 2) * 2.0 * r + 0.37),
                                          static_cast<float>((j - kGridSide / 2) * 2.0 * r - 0.61));
                        const ValueGradient2 g = evaluateFilteredWithGradient(noise, x, fp);
                        c.add(glm::dvec3(g.gradient, 0.0));
                    }
                }
                expectClose(c.covariance(), embed(analyticGradientCovariance(p, J)),
                            std::string(toString(mode)) + " " + std::string(toString(window)) +
                                " J00/r " + std::to_string(J[0][0] / r));
            }
        }
}

TEST(GradientVariance, SurfaceAndSlicedMatchTheClosedForm) {
    const PlaneBasis f = planeBasis(glm::dvec3(0.3, -0.5, 0.81), glm::dvec3(0.7, -0.2, 0.4));
    const glm::dvec3 direction(0.7, -0.2, 0.4);
    auto points = [&](double r, auto&& add) {
        for (int j = 0; j < kGridSide; ++j) {
            for (int i = 0; i < kGridSide; ++i) {
                SurfacePoint s;
                s.p = glm::vec3((i - kGridSide / 2) * 2.0 * r * f.t +
                                (j - kGridSide / 2) * 2.0 * r * f.b + 0.3 * f.n);
                s.n = glm::vec3(f.n);
                s.direction = glm::vec3(direction);
                add(s);
            }
        }
    };
    for (Window window : {Window::Truncated, Window::Smooth})
        for (SurfaceMode mode :
             {SurfaceMode::Anisotropic, SurfaceMode::Isotropic, SurfaceMode::BandLimitedPartial}) {
            GaborParams p = surfaceParams(mode);
            p.window = window;
            const SurfaceNoise noise(p);
            for (double s1 : {0.0, 0.4}) {
                glm::dvec3 dpdx, dpdy;
                footprint(f, s1 * noise.radius(), 0.3 * s1 * noise.radius(), 0.7, dpdx, dpdy);
                CovarianceSum c;
                points(noise.radius(), [&](const SurfacePoint& s) {
                    c.add(glm::dvec3(
                        evaluateFilteredWithGradient(noise, s, glm::vec3(dpdx), glm::vec3(dpdy))
                            .gradient));
                });
                expectClose(c.covariance(),
                            analyticSurfaceGradientCovariance(p, f.n, direction, dpdx, dpdy),
                            modeName(mode) + " " + std::string(toString(window)) + " s1 " +
                                std::to_string(s1));
            }
        }
    for (Window window : {Window::Truncated, Window::Smooth})
        for (NoiseType type : {NoiseType::Anisotropic, NoiseType::Isotropic}) {
            SolidParams sp = solidParams(type);
            sp.noise.window = window;
            // F nearly in the plane: along the usual test direction, nearly normal to this plane,
            // the gradient would be mostly the envelope's, whose energy the 3D cut trims by 3.5%
            // (gabor/gradient_statistics.h), above the tolerance.
            sp.direction = glm::dvec3(0.8, 0.6, 0.1);
            const SolidNoise noise(sp);
            for (double s1 : {0.0, 0.4}) {
                glm::dvec3 dpdx, dpdy;
                footprint(f, s1 * noise.radius(), 0.3 * s1 * noise.radius(), 0.7, dpdx, dpdy);
                CovarianceSum c;
                points(noise.radius(), [&](const SurfacePoint& s) {
                    c.add(glm::dvec3(
                        evaluateSlicedWithGradient(noise, s, glm::vec3(dpdx), glm::vec3(dpdy))
                            .gradient));
                });
                expectClose(c.covariance(), analyticSlicedGradientCovariance(sp, f.n, dpdx, dpdy),
                            "sliced " + std::string(toString(type)) + " " +
                                std::string(toString(window)) + " s1 " + std::to_string(s1));
            }
        }
}

// The trace's closed form in the orientation (I0, I1) against the trace of the full quadrature,
// every mode (band-limited over a full and a partial circle), footprints from 0 to several r,
// round and 10:1; and the surface version against the surface covariance's trace.
TEST(GradientVariance, TraceClosedFormMatchesTheQuadratureTrace) {
    GaborParams full = bandLimitedParams();
    full.w0Min = 0.0;
    full.w0Max = 2.0 * kPi;
    for (const GaborParams& p :
         {anisotropicParams(), isotropicParams(), bandLimitedParams(), full}) {
        const double r = kernelRadius(p.a);
        for (double s : {0.0, 0.05, 0.3, 1.0, 4.0}) {
            for (double aspect : {1.0, 0.1}) {
                const glm::dmat2 J(s * r * 0.8, s * r * 0.6, -s * r * 0.6 * aspect,
                                   s * r * 0.8 * aspect);
                const glm::dmat2 c = analyticGradientCovariance(p, J);
                const double trace = c[0][0] + c[1][1];
                EXPECT_NEAR(analyticGradientVarianceTrace(p, J), trace, 1e-6 * trace + 1e-15)
                    << toString(p.type) << " s " << s << " aspect " << aspect;
            }
        }
    }
    const glm::dvec3 n(0.3, -0.5, 0.81), direction(0.7, -0.2, 0.4);
    for (SurfaceMode mode : kSurfaceModes) {
        const GaborParams p = surfaceParams(mode);
        const glm::dvec3 dpdx(4.0, 1.0, 0.5), dpdy(-1.0, 3.0, 2.0);
        const glm::dmat3 c = analyticSurfaceGradientCovariance(p, n, direction, dpdx, dpdy);
        const double trace = c[0][0] + c[1][1] + c[2][2];
        EXPECT_NEAR(analyticSurfaceGradientVarianceTrace(p, n, direction, dpdx, dpdy), trace,
                    1e-6 * trace)
            << modeName(mode);
    }
}

// The unfiltered closed form against a direct quadrature of grad g grad g^T over the plane for
// one kernel (the spectrum-based derivation checked independently of any noise evaluation).
TEST(GradientVariance, ClosedFormMatchesDirectIntegrationOfOneKernel) {
    GaborParams p = anisotropicParams();
    p.impulsesPerKernel = 1;
    const double a = p.a, K = p.K;
    const glm::dvec2 F = p.F0 * glm::dvec2(std::cos(p.w0), std::sin(p.w0));
    glm::dmat2 integral(0.0);
    const double step = 0.25, extent = 6.0 / a;
    for (double y = -extent; y <= extent; y += step) {
        for (double x = -extent; x <= extent; x += step) {
            const glm::dvec2 d(x, y);
            const double e = K * std::exp(-kPi * a * a * glm::dot(d, d));
            const double phase = 2.0 * kPi * glm::dot(F, d);
            const glm::dvec2 g =
                e * (-2.0 * kPi * a * a * std::cos(phase) * d - 2.0 * kPi * std::sin(phase) * F);
            integral += glm::outerProduct(g, g) * step * step;
        }
    }
    const glm::dmat2 expected = impulseDensity(p) * kMeanW2 * integral;
    const glm::dmat2 closed = analyticGradientCovariance(p);
    for (int c = 0; c < 2; ++c)
        for (int r = 0; r < 2; ++r)
            EXPECT_NEAR(closed[c][r], expected[c][r], 1e-6 * std::abs(expected[0][0]));
}

}  // namespace
}  // namespace gabor::test
