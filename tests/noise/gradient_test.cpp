// The analytic gradient of the noise (gabor/gradient.h) against central differences of the value,
// and its SIMD paths against the scalar references on every Highway target compiled in.
//
// Central differences: the truncated kernels step at their cut (5% of the envelope, unfiltered),
// where the value is not differentiable; points with an impulse within 1.5 h of the cut (a step
// of h moves |d| by at most h) are skipped (the check counts them so it cannot skip everything).
// The filtered checks lower the cuts to 1e-8 of the peak, where the steps are far below the
// tolerance. Central differences with h = r / 1000 err by h^2 |N'''| / 6 (about 1e-4 of the
// gradient's scale) and by the float rounding of the values over 2h (a few 1e-5): the tolerance is
// 2e-3 of the gradients' RMS.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <hwy/targets.h>
#include <glm/glm.hpp>

#include "gabor/filter.h"
#include "gabor/gradient.h"
#include "gabor/noise.h"
#include "gabor/solid_noise.h"
#include "gabor/surface_noise.h"
#include "noise_test_util.h"
#include "surface_test_util.h"

namespace gabor::test {
namespace {

constexpr NoiseType kGradientModes[] = {NoiseType::Anisotropic, NoiseType::Isotropic,
                                        NoiseType::BandLimited};

// Whether some impulse of the 3 x 3 cells around x lies within `margin` of the cut circle |d| = r.
bool nearCut2D(const GaborNoise& noise, glm::vec2 x, double margin) {
    const double r = noise.radius();
    const glm::ivec2 base(glm::floor(glm::dvec2(x) / r));
    CellImpulses imp;
    for (int j = -1; j <= 1; ++j) {
        for (int i = -1; i <= 1; ++i) {
            const glm::ivec2 c = base + glm::ivec2(i, j);
            noise.cellImpulses(c, imp);
            for (int q = 0; q < imp.count; ++q) {
                const glm::dvec2 pos = (glm::dvec2(c) + glm::dvec2(imp.u[q], imp.v[q])) * r;
                if (std::abs(glm::length(glm::dvec2(x) - pos) - r) < margin) return true;
            }
        }
    }
    return false;
}

template <class Noise>
bool nearCut3D(const Noise& noise, glm::vec3 x, double margin) {
    const double r = noise.radius();
    for (const Impulse3D& imp : impulsesAround(noise, glm::dvec3(x), 1)) {
        if (std::abs(glm::length(glm::dvec3(x) - imp.position) - r) < margin) return true;
    }
    return false;
}

// Accumulates |analytic - difference|^2 against |analytic|^2.
struct ErrorStats {
    double err2 = 0.0, ref2 = 0.0, maxErr = 0.0;
    int n = 0;
    void add(double analytic, double difference) {
        err2 += (analytic - difference) * (analytic - difference);
        ref2 += analytic * analytic;
        maxErr = std::max(maxErr, std::abs(analytic - difference));
        ++n;
    }
    double rmsRef() const { return std::sqrt(ref2 / n); }
    double rmsErr() const { return std::sqrt(err2 / n); }
};

std::vector<glm::vec2> points2D(int count, float spread, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-spread, spread);
    std::vector<glm::vec2> out;
    for (int i = 0; i < count; ++i)
        out.emplace_back(pos(rng), pos(rng));
    return out;
}

FilterOptions lowCuts() {
    FilterOptions o;
    o.relativeCut = 1e-8;
    o.minAmplitude = 1e-8;
    return o;
}

TEST(Gradient2D, UnfilteredMatchesCentralDifferences) {
    for (NoiseType mode : kGradientModes) {
        const GaborNoise noise(modeParams(mode));
        const float h = noise.radius() * 1e-3f;
        ErrorStats e;
        int skipped = 0;
        for (glm::vec2 x : points2D(400, 2000.0f, 3)) {
            if (nearCut2D(noise, x, 1.5 * h)) {
                ++skipped;
                continue;
            }
            const ValueGradient2 g = evaluateWithGradientScalar(noise, x);
            EXPECT_FLOAT_EQ(g.value, noise.evaluateScalar(x));
            for (int axis = 0; axis < 2; ++axis) {
                glm::vec2 step(0.0f);
                step[axis] = h;
                const double fd = (double(noise.evaluateScalar(x + step)) -
                                   double(noise.evaluateScalar(x - step))) /
                                  (double((x + step)[axis]) - double((x - step)[axis]));
                e.add(g.gradient[axis], fd);
            }
        }
        EXPECT_LT(skipped, 200) << toString(mode);  // about 130 expected
        EXPECT_GT(e.rmsRef(), 0.1) << toString(mode);
        EXPECT_LT(e.rmsErr(), 2e-3 * e.rmsRef()) << toString(mode);
        EXPECT_LT(e.maxErr, 2e-2 * e.rmsRef()) << toString(mode);
    }
}

TEST(Gradient2D, FilteredMatchesCentralDifferencesAtAFixedFootprint) {
    for (NoiseType mode : kGradientModes) {
        const GaborNoise noise(modeParams(mode));
        const double r = noise.radius();
        // An anisotropic footprint (0.6 r by 0.15 r, rotated), so the full 2x2 envelope is used.
        const glm::dmat2 J(0.5 * r, 0.2 * r, -0.05 * r, 0.12 * r);
        const FootprintFilter fp(noise, J, lowCuts());
        ASSERT_EQ(fp.mode(), FootprintFilter::Mode::Filtered);
        const float h = noise.radius() * 1e-3f;
        ErrorStats e;
        for (glm::vec2 x : points2D(150, 2000.0f, 5)) {
            const ValueGradient2 g = evaluateFilteredWithGradientScalar(noise, x, fp);
            EXPECT_NEAR(g.value, evaluateFilteredScalar(noise, x, fp), 1e-5);
            for (int axis = 0; axis < 2; ++axis) {
                glm::vec2 step(0.0f);
                step[axis] = h;
                const double fd = (double(evaluateFilteredScalar(noise, x + step, fp)) -
                                   double(evaluateFilteredScalar(noise, x - step, fp))) /
                                  (double((x + step)[axis]) - double((x - step)[axis]));
                e.add(g.gradient[axis], fd);
            }
        }
        EXPECT_GT(e.rmsRef(), 0.01) << toString(mode);
        EXPECT_LT(e.rmsErr(), 2e-3 * e.rmsRef()) << toString(mode);
        EXPECT_LT(e.maxErr, 2e-2 * e.rmsRef()) << toString(mode);
    }
}

// The smooth window's kernels are C1 across their radius, so central differences hold at every
// point, none skipped; unfiltered, and filtered at the fixed footprint (the window of each
// filtered kernel's own 5% ellipse, whatever the relative cut; docs/relief.md). The filtered
// checks lower the amplitude cut (minAmplitude), which stays a hard cut of at most 1% of K.
TEST(Gradient2D, SmoothWindowMatchesCentralDifferencesEverywhere) {
    for (NoiseType mode : kGradientModes) {
        GaborParams p = modeParams(mode);
        p.window = Window::Smooth;
        const GaborNoise noise(p);
        const double r = noise.radius();
        const FootprintFilter fp(noise, glm::dmat2(0.5 * r, 0.2 * r, -0.05 * r, 0.12 * r),
                                 lowCuts());
        const float h = noise.radius() * 1e-3f;
        ErrorStats e, ef;
        for (glm::vec2 x : points2D(300, 2000.0f, 3)) {
            const ValueGradient2 g = evaluateWithGradientScalar(noise, x);
            const ValueGradient2 gf = evaluateFilteredWithGradientScalar(noise, x, fp);
            EXPECT_NEAR(g.value, noise.evaluateScalar(x), 1e-5);
            for (int axis = 0; axis < 2; ++axis) {
                glm::vec2 step(0.0f);
                step[axis] = h;
                const double run = double((x + step)[axis]) - double((x - step)[axis]);
                e.add(g.gradient[axis], (double(noise.evaluateScalar(x + step)) -
                                         double(noise.evaluateScalar(x - step))) /
                                            run);
                ef.add(gf.gradient[axis], (double(evaluateFilteredScalar(noise, x + step, fp)) -
                                           double(evaluateFilteredScalar(noise, x - step, fp))) /
                                              run);
            }
        }
        for (const ErrorStats* s : {&e, &ef}) {
            EXPECT_GT(s->rmsRef(), 0.01) << toString(mode);
            EXPECT_LT(s->rmsErr(), 2e-3 * s->rmsRef()) << toString(mode);
            EXPECT_LT(s->maxErr, 2e-2 * s->rmsRef()) << toString(mode);
        }
    }
}

TEST(Gradient2D, ZeroFootprintIsTheUnfilteredGradientAndBadInputTheMean) {
    const GaborNoise noise(isotropicParams());
    const glm::vec2 x(123.4f, -56.7f);
    const ValueGradient2 u = evaluateWithGradientScalar(noise, x);
    const ValueGradient2 f = evaluateFilteredWithGradient(noise, x, glm::mat2(0.0f));
    EXPECT_NEAR(f.value, u.value, 1e-5);
    EXPECT_NEAR(f.gradient.x, u.gradient.x, 1e-5);
    EXPECT_NEAR(f.gradient.y, u.gradient.y, 1e-5);
    const glm::vec2 bad(std::nanf(""), 1.0f);
    EXPECT_EQ(evaluateWithGradient(noise, bad).value, 0.0f);
    EXPECT_EQ(evaluateWithGradient(noise, bad).gradient, glm::vec2(0.0f));
    const glm::mat2 huge(1e30f);
    const ValueGradient2 m = evaluateFilteredWithGradient(noise, x, huge);
    EXPECT_EQ(m.value, 0.0f);
    EXPECT_EQ(m.gradient, glm::vec2(0.0f));
}

// On each target: the SIMD value within 1e-4 sigma of the scalar reference's, the gradient
// within 1e-4 of the gradient's RMS (a dropped or extra kernel would show as 1e-2 and more).
void expectSimd2DMatchesScalar(const std::string& target) {
    for (NoiseType mode : kGradientModes) {
        const GaborParams p = modeParams(mode);
        const GaborNoise noise(p);
        const double sigma = std::sqrt(analyticVariance(p));
        const double r = noise.radius();
        const glm::dmat2 footprints[] = {glm::dmat2(0.0), glm::dmat2(0.1 * r, 0.0, 0.0, 0.1 * r),
                                         glm::dmat2(0.5 * r, 0.2 * r, -0.05 * r, 0.12 * r),
                                         glm::dmat2(2.0 * r, 0.0, 0.3 * r, 1.5 * r)};
        for (const glm::dmat2& J : footprints) {
            const FootprintFilter fp(noise, J);
            double valueErr2 = 0.0, gradErr2 = 0.0, grad2 = 0.0;
            int n = 0;
            for (glm::vec2 x : points2D(200, 5000.0f, 11)) {
                const ValueGradient2 a = evaluateFilteredWithGradient(noise, x, fp);
                const ValueGradient2 b = evaluateFilteredWithGradientScalar(noise, x, fp);
                valueErr2 += (a.value - b.value) * (a.value - b.value);
                const glm::vec2 d = a.gradient - b.gradient;
                gradErr2 += glm::dot(d, d);
                grad2 += glm::dot(b.gradient, b.gradient);
                ++n;
                if (J == glm::dmat2(0.0)) {
                    const ValueGradient2 u = evaluateWithGradient(noise, x);
                    EXPECT_NEAR(u.value, noise.evaluate(x), 1e-4 * sigma) << target;
                }
            }
            const std::string where =
                target + " " + std::string(toString(mode)) + " J00 " + std::to_string(J[0][0] / r);
            EXPECT_LT(std::sqrt(valueErr2 / n), 1e-4 * sigma) << where;
            EXPECT_LT(std::sqrt(gradErr2 / n), 1e-4 * std::sqrt(grad2 / n) + 1e-7) << where;
        }
    }
}

TEST(Gradient2D, SimdMatchesTheScalarReferenceOnEveryTarget) {
    const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
    ASSERT_FALSE(targets.empty());
    for (std::int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        expectSimd2DMatchesScalar(hwy::TargetName(target));
    }
    hwy::SetSupportedTargetsForTest(0);
}

// ---- surface and sliced noise

// Points on an oblique plane through `origin` (so the frame is neither axis-aligned nor the
// tangentFrame of an axis), with a direction field that is not in the plane.
struct PlaneQuery {
    PlaneBasis basis;
    std::vector<glm::vec3> points;
};

PlaneQuery planeQuery(int count, unsigned seed) {
    PlaneQuery q;
    q.basis = planeBasis(glm::dvec3(0.3, -0.5, 0.81), glm::dvec3(0.7, -0.2, 0.4));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> pos(-1500.0, 1500.0);
    for (int i = 0; i < count; ++i) {
        const glm::dvec3 p = glm::dvec3(40.0, -70.0, 15.0) + pos(rng) * q.basis.t +
                             pos(rng) * q.basis.b + 0.1 * pos(rng) * q.basis.n;
        q.points.emplace_back(p);
    }
    return q;
}

SurfacePoint at(const PlaneQuery& q, glm::vec3 p) {
    SurfacePoint s;
    s.p = p;
    s.n = glm::vec3(q.basis.n);
    s.direction = glm::vec3(0.7f, -0.2f, 0.4f);
    return s;
}

// Central differences along t and b of value(s) against dot(gradient, t or b), and the
// gradient's normal component (must be 0).
template <class Value, class Gradient, class Skip>
void expectSurfaceCentralDifferences(const PlaneQuery& q, float h, Value&& value,
                                     Gradient&& gradient, Skip&& skip, const std::string& name) {
    ErrorStats e;
    int skipped = 0;
    for (glm::vec3 p : q.points) {
        if (skip(p)) {
            ++skipped;
            continue;
        }
        const SurfacePoint s = at(q, p);
        const ValueGradient3 g = gradient(s);
        EXPECT_NEAR(g.value, value(s), 1e-5) << name;
        EXPECT_NEAR(glm::dot(g.gradient, s.n), 0.0, 1e-5) << name;
        for (const glm::dvec3 axis : {q.basis.t, q.basis.b}) {
            SurfacePoint plus = s, minus = s;
            plus.p = glm::vec3(glm::dvec3(p) + double(h) * axis);
            minus.p = glm::vec3(glm::dvec3(p) - double(h) * axis);
            const double run = glm::dot(glm::dvec3(plus.p) - glm::dvec3(minus.p), axis);
            const double fd = (double(value(plus)) - double(value(minus))) / run;
            e.add(glm::dot(glm::dvec3(g.gradient), axis), fd);
        }
    }
    EXPECT_LT(skipped, static_cast<int>(q.points.size()) * 6 / 10) << name;  // 44% expected
    EXPECT_GT(e.rmsRef(), 0.01) << name;
    EXPECT_LT(e.rmsErr(), 3e-3 * e.rmsRef()) << name;
    EXPECT_LT(e.maxErr, 3e-2 * e.rmsRef()) << name;
}

TEST(GradientSurface, UnfilteredAndFilteredMatchCentralDifferences) {
    const PlaneQuery q = planeQuery(250, 7);
    for (SurfaceMode mode : kSurfaceModes) {
        const SurfaceNoise noise(surfaceParams(mode));
        const float h = noise.radius() * 1e-3f;
        expectSurfaceCentralDifferences(
            q, h, [&](const SurfacePoint& s) { return noise.evaluateScalar(s); },
            [&](const SurfacePoint& s) { return evaluateWithGradientScalar(noise, s); },
            [&](glm::vec3 p) { return nearCut3D(noise, p, 1.5 * h); }, modeName(mode));
        glm::dvec3 dpdx, dpdy;
        footprint(q.basis, 0.5 * noise.radius(), 0.15 * noise.radius(), 0.4, dpdx, dpdy);
        const FilterOptions o = lowCuts();
        expectSurfaceCentralDifferences(
            q, h,
            [&](const SurfacePoint& s) {
                return noise.evaluateFilteredScalar(s, glm::vec3(dpdx), glm::vec3(dpdy), o);
            },
            [&](const SurfacePoint& s) {
                return evaluateFilteredWithGradientScalar(noise, s, glm::vec3(dpdx),
                                                          glm::vec3(dpdy), o);
            },
            [](glm::vec3) { return false; }, modeName(mode) + " filtered");
    }
}

TEST(GradientSliced, UnfilteredAndFilteredMatchCentralDifferences) {
    const PlaneQuery q = planeQuery(250, 9);
    for (NoiseType type : kSolidTypes) {
        SolidParams sp = solidParams(type);
        // F mostly in the plane (the usual test direction is nearly normal to it, which leaves a
        // gradient small against the float rounding of the differences).
        sp.direction = glm::dvec3(0.8, 0.6, 0.1);
        const SolidNoise noise(sp);
        const float h = noise.radius() * 1e-3f;
        const glm::vec3 zero(0.0f);
        const std::string name = "sliced " + std::string(toString(type));
        expectSurfaceCentralDifferences(
            q, h, [&](const SurfacePoint& s) { return noise.evaluateScalar(s.p); },
            [&](const SurfacePoint& s) {
                return evaluateSlicedWithGradientScalar(noise, s, zero, zero);
            },
            [&](glm::vec3 p) { return nearCut3D(noise, p, 1.5 * h); }, name);
        glm::dvec3 dpdx, dpdy;
        footprint(q.basis, 0.5 * noise.radius(), 0.15 * noise.radius(), 0.4, dpdx, dpdy);
        const FilterOptions o = lowCuts();
        expectSurfaceCentralDifferences(
            q, h,
            [&](const SurfacePoint& s) {
                return noise.evaluateSlicedScalar(s, glm::vec3(dpdx), glm::vec3(dpdy), o);
            },
            [&](const SurfacePoint& s) {
                return evaluateSlicedWithGradientScalar(noise, s, glm::vec3(dpdx), glm::vec3(dpdy),
                                                        o);
            },
            [](glm::vec3) { return false; }, name + " filtered");
    }
}

// The smooth window's central differences, as Gradient2D's, on surfaces and for sliced solid noise,
// unfiltered and filtered.
TEST(GradientSurface, SmoothWindowMatchesCentralDifferencesEverywhere) {
    const PlaneQuery q = planeQuery(200, 7);
    const FilterOptions o = lowCuts();
    for (SurfaceMode mode : kSurfaceModes) {
        GaborParams p = surfaceParams(mode);
        p.window = Window::Smooth;
        const SurfaceNoise noise(p);
        const float h = noise.radius() * 1e-3f;
        glm::dvec3 dpdx, dpdy;
        footprint(q.basis, 0.5 * noise.radius(), 0.15 * noise.radius(), 0.4, dpdx, dpdy);
        expectSurfaceCentralDifferences(
            q, h, [&](const SurfacePoint& s) { return noise.evaluateScalar(s); },
            [&](const SurfacePoint& s) { return evaluateWithGradientScalar(noise, s); },
            [](glm::vec3) { return false; }, "smooth " + modeName(mode));
        expectSurfaceCentralDifferences(
            q, h,
            [&](const SurfacePoint& s) {
                return noise.evaluateFilteredScalar(s, glm::vec3(dpdx), glm::vec3(dpdy), o);
            },
            [&](const SurfacePoint& s) {
                return evaluateFilteredWithGradientScalar(noise, s, glm::vec3(dpdx),
                                                          glm::vec3(dpdy), o);
            },
            [](glm::vec3) { return false; }, "smooth " + modeName(mode) + " filtered");
    }
    for (NoiseType type : kSolidTypes) {
        SolidParams sp = solidParams(type);
        sp.direction = glm::dvec3(0.8, 0.6, 0.1);
        sp.noise.window = Window::Smooth;
        const SolidNoise noise(sp);
        const float h = noise.radius() * 1e-3f;
        glm::dvec3 dpdx, dpdy;
        footprint(q.basis, 0.5 * noise.radius(), 0.15 * noise.radius(), 0.4, dpdx, dpdy);
        for (double scale : {0.0, 1.0}) {
            const glm::vec3 x(dpdx * scale), y(dpdy * scale);
            expectSurfaceCentralDifferences(
                q, h, [&](const SurfacePoint& s) { return noise.evaluateSlicedScalar(s, x, y, o); },
                [&](const SurfacePoint& s) {
                    return evaluateSlicedWithGradientScalar(noise, s, x, y, o);
                },
                [](glm::vec3) { return false; },
                "smooth sliced " + std::string(toString(type)) + " footprint " +
                    std::to_string(scale));
        }
    }
}

void expectSimd3DMatchesScalar(const std::string& target) {
    const PlaneQuery q = planeQuery(80, 13);
    auto check = [&](auto&& fast, auto&& scalar, double sigma, const std::string& name) {
        double valueErr2 = 0.0, gradErr2 = 0.0, grad2 = 0.0;
        int n = 0;
        for (glm::vec3 p : q.points) {
            const SurfacePoint s = at(q, p);
            const ValueGradient3 a = fast(s), b = scalar(s);
            valueErr2 += (a.value - b.value) * (a.value - b.value);
            const glm::vec3 d = a.gradient - b.gradient;
            gradErr2 += glm::dot(d, d);
            grad2 += glm::dot(b.gradient, b.gradient);
            ++n;
        }
        EXPECT_GT(grad2, 0.0) << target << " " << name;
        EXPECT_LT(std::sqrt(valueErr2 / n), 1e-4 * sigma) << target << " " << name;
        EXPECT_LT(std::sqrt(gradErr2 / n), 1e-4 * std::sqrt(grad2 / n)) << target << " " << name;
    };
    for (SurfaceMode mode : kSurfaceModes) {
        const GaborParams p = surfaceParams(mode);
        const SurfaceNoise noise(p);
        const double sigma = std::sqrt(analyticSurfaceVariance(p));
        check([&](const SurfacePoint& s) { return evaluateWithGradient(noise, s); },
              [&](const SurfacePoint& s) { return evaluateWithGradientScalar(noise, s); }, sigma,
              modeName(mode));
        glm::dvec3 dpdx, dpdy;
        footprint(q.basis, 0.7 * noise.radius(), 0.2 * noise.radius(), 1.1, dpdx, dpdy);
        check(
            [&](const SurfacePoint& s) {
                return evaluateFilteredWithGradient(noise, s, glm::vec3(dpdx), glm::vec3(dpdy));
            },
            [&](const SurfacePoint& s) {
                return evaluateFilteredWithGradientScalar(noise, s, glm::vec3(dpdx),
                                                          glm::vec3(dpdy));
            },
            sigma, modeName(mode) + " filtered");
    }
    for (NoiseType type : kSolidTypes) {
        const SolidParams sp = solidParams(type);
        const SolidNoise noise(sp);
        const double sigma = std::sqrt(analyticSolidVariance(sp));
        for (double s1 : {0.0, 0.7}) {
            glm::dvec3 dpdx, dpdy;
            footprint(q.basis, s1 * noise.radius(), 0.2 * s1 * noise.radius(), 1.1, dpdx, dpdy);
            check(
                [&](const SurfacePoint& s) {
                    return evaluateSlicedWithGradient(noise, s, glm::vec3(dpdx), glm::vec3(dpdy));
                },
                [&](const SurfacePoint& s) {
                    return evaluateSlicedWithGradientScalar(noise, s, glm::vec3(dpdx),
                                                            glm::vec3(dpdy));
                },
                sigma, "sliced " + std::string(toString(type)) + " s1 " + std::to_string(s1));
        }
    }
}

TEST(GradientSurface, SimdMatchesTheScalarReferenceOnEveryTarget) {
    const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
    ASSERT_FALSE(targets.empty());
    for (std::int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        expectSimd3DMatchesScalar(hwy::TargetName(target));
    }
    hwy::SetSupportedTargetsForTest(0);
}

}  // namespace
}  // namespace gabor::test
