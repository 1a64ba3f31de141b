// The smooth kernel window (Window::Smooth, docs/relief.md): its parameter, the radial integrals
// its statistics rest on (checked against the Gaussian's closed forms with the window off), the
// continuity of value and gradient across the kernel radius (where the truncated kernel steps),
// the SIMD paths against the scalar references on every Highway target, and the variance and
// spectrum of the smooth noise against their analytic forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <hwy/targets.h>
#include <glm/glm.hpp>

#include "../../noise/src/window_statistics.h"
#include "gabor/filter.h"
#include "gabor/gradient.h"
#include "gabor/noise.h"
#include "gabor/solid_noise.h"
#include "gabor/spectrum.h"
#include "gabor/statistics.h"
#include "gabor/surface_noise.h"
#include "noise_test_util.h"
#include "surface_test_util.h"

namespace gabor::test {
namespace {

constexpr NoiseType kModes[] = {NoiseType::Anisotropic, NoiseType::Isotropic,
                                NoiseType::BandLimited};

GaborParams smooth(GaborParams p) {
    p.window = Window::Smooth;
    return p;
}

TEST(WindowParams, ParsesAndPrintsBothWindows) {
    EXPECT_EQ(GaborParams{}.window, Window::Truncated);
    for (Window w : {Window::Truncated, Window::Smooth}) {
        EXPECT_EQ(parseWindow(toString(w)), w);
    }
    EXPECT_EQ(toString(Window::Smooth), "smooth");
    EXPECT_FALSE(parseWindow("Smooth").has_value());
    EXPECT_FALSE(parseWindow("gaussian").has_value());
}

// ---- the radial integrals

// With the window off and the cut far out (exp(-2 pi 36) is nothing), the quadrature must give
// the untruncated Gaussian's closed forms: 2D energy (1 + e) / 4, gradient pi (1 + e) / 4 I +
// pi^2 F F^T; 3D energy (1 + e) / (4 sqrt 2), gradient pi (1 + e) / (4 sqrt 2) I + pi^2 / sqrt 2
// F F^T; e = exp(-2 pi q^2). This checks the angular integrals (Bessel functions) the smooth
// window's moments use.
TEST(WindowMoments, QuadratureGivesTheGaussianClosedFormsWithoutAWindow) {
    const double pi = kPi, s2 = std::sqrt(2.0);
    for (double q : {0.0, 0.3, 1.25, 3.0}) {
        const double e = std::exp(-2.0 * pi * q * q);
        const gabor::detail::KernelMoments2D m = gabor::detail::radialMoments2D(q, false, 6.0);
        EXPECT_NEAR(m.energy, (1.0 + e) / 4.0, 1e-7) << q;
        EXPECT_NEAR(m.c0, pi * (1.0 + e) / 4.0, 1e-7) << q;
        EXPECT_NEAR(m.c1, pi * pi * q * q, 1e-7 * (1.0 + q * q)) << q;
        const gabor::detail::KernelMoments3D d = gabor::detail::radialMoments3D(q, false, 6.0);
        EXPECT_NEAR(d.energy, (1.0 + e) / (4.0 * s2), 1e-7) << q;
        EXPECT_NEAR(d.d0, pi * (1.0 + e) / (4.0 * s2), 1e-7) << q;
        EXPECT_NEAR(d.d1, pi * pi * q * q / s2, 1e-7 * (1.0 + q * q)) << q;
        // The Gaussian's Hankel transform: exp(-pi nu^2).
        EXPECT_NEAR(gabor::detail::radialHankel2D(q, false, 6.0), std::exp(-pi * q * q), 1e-7) << q;
    }
}

// The tables interpolate the direct quadrature between and beyond their nodes (to 1e-5).
TEST(WindowMoments, TablesMatchDirectQuadrature) {
    const double rc = gabor::detail::unitWindowRadius();
    for (double q : {0.0, 0.017, 0.5, 1.234, 2.71, 7.77, 15.99, 17.5}) {
        const gabor::detail::KernelMoments2D t = gabor::detail::smoothMoments2D(q);
        const gabor::detail::KernelMoments2D m = gabor::detail::radialMoments2D(q, true, rc);
        const gabor::detail::KernelMoments3D t3 = gabor::detail::smoothMoments3D(q);
        const gabor::detail::KernelMoments3D m3 = gabor::detail::radialMoments3D(q, true, rc);
        EXPECT_NEAR(t.energy, m.energy, 1e-5 * m.energy) << q;
        EXPECT_NEAR(t.c0, m.c0, 1e-5 * m.c0) << q;
        EXPECT_NEAR(t.c1, m.c1, 1e-5 * (m.c0 + std::abs(m.c1))) << q;
        EXPECT_NEAR(t3.energy, m3.energy, 1e-5 * m3.energy) << q;
        EXPECT_NEAR(t3.d0, m3.d0, 1e-5 * m3.d0) << q;
        EXPECT_NEAR(t3.d1, m3.d1, 1e-5 * (m3.d0 + std::abs(m3.d1))) << q;
        EXPECT_NEAR(gabor::detail::smoothHankel2D(q), gabor::detail::radialHankel2D(q, true, rc),
                    1e-5)
            << q;
    }
}

// ---- continuity across the radius

// The mean, over impulses i near x0, of |N(c_i + (r + eps) e) - N(c_i + (r - eps) e)| (e a
// direction per impulse, eps = 1e-5 r), for the value and for the gradient: the step that kernel i
// makes at its radius, plus the smooth change of the others over 2 eps (about 1e-4 here).
struct EdgeSteps {
    double value = 0.0, gradient = 0.0;
};

template <class Value, class Gradient>
EdgeSteps edgeSteps(const GaborNoise& noise, Value&& value, Gradient&& gradient) {
    const double r = noise.radius();
    const double eps = 1e-5 * r;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
    EdgeSteps s;
    int n = 0;
    CellImpulses imp;
    for (int cy = -2; cy <= 2; ++cy) {
        for (int cx = -2; cx <= 2; ++cx) {
            noise.cellImpulses(glm::ivec2(cx, cy), imp);
            for (int i = 0; i < imp.count; ++i) {
                const glm::dvec2 c = (glm::dvec2(cx, cy) + glm::dvec2(imp.u[i], imp.v[i])) * r;
                const double t = angle(rng);
                const glm::dvec2 e(std::cos(t), std::sin(t));
                const glm::vec2 in(c + (r - eps) * e), out(c + (r + eps) * e);
                s.value += std::abs(double(value(out)) - double(value(in)));
                s.gradient += glm::length(glm::dvec2(gradient(out) - gradient(in)));
                ++n;
            }
        }
    }
    EXPECT_GT(n, 50);
    s.value /= n;
    s.gradient /= n;
    return s;
}

// Truncated: each kernel steps by |w| K exp(-pi a^2 r^2) |cos| = 0.05 |w| |cos| (mean 0.016 K)
// and its gradient by about as much, so the check sees them; smooth: W and W' vanish at r, and
// what is left is the smooth change over 2 eps. On the scalar reference and the SIMD path.
TEST(WindowContinuity, SmoothHasNoStepInValueOrGradientAtTheRadius) {
    for (NoiseType mode : kModes) {
        GaborParams p = modeParams(mode);
        p.impulsesPerKernel = 8;  // fewer overlapping kernels: the smooth change is smaller
        for (Window window : {Window::Truncated, Window::Smooth}) {
            p.window = window;
            const GaborNoise noise(p);
            const EdgeSteps scalar = edgeSteps(
                noise, [&](glm::vec2 x) { return noise.evaluateScalar(x); },
                [&](glm::vec2 x) { return evaluateWithGradientScalar(noise, x).gradient; });
            const EdgeSteps fast = edgeSteps(
                noise, [&](glm::vec2 x) { return noise.evaluate(x); },
                [&](glm::vec2 x) { return evaluateWithGradient(noise, x).gradient; });
            const std::string name =
                std::string(toString(mode)) + " " + std::string(toString(window));
            for (const EdgeSteps& s : {scalar, fast}) {
                std::printf("  %s: mean step of value %.3g, of gradient %.3g\n", name.c_str(),
                            s.value, s.gradient);
                if (window == Window::Truncated) {
                    EXPECT_GT(s.value, 5e-3) << name;
                    EXPECT_GT(s.gradient, 2e-3) << name;
                } else {
                    EXPECT_LT(s.value, 1e-3) << name;
                    EXPECT_LT(s.gradient, 2e-4) << name;
                }
            }
        }
    }
}

// The same for surface noise (a spherical window of the 3D distance) and solid noise, whose
// kernels are cut where the point's 3D distance to the impulse crosses r.
TEST(WindowContinuity, SurfaceAndSolidHaveNoStepAtTheRadius) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(0.3, -0.5, 0.81));
    for (Window window : {Window::Truncated, Window::Smooth}) {
        GaborParams p = isotropicParams();
        p.impulsesPerKernel = 8;
        p.window = window;
        const SurfaceNoise surface(p);
        SolidParams sp;
        sp.noise = p;
        const SolidNoise solid(sp);
        const double r = surface.radius(), eps = 1e-5 * r;
        double value = 0.0, gradient = 0.0, solidValue = 0.0;
        int count = 0;
        for (const Impulse3D& imp : impulsesAround(surface, glm::dvec3(0.0), 1)) {
            // A tangent direction at the impulse: points at distance r -+ eps in the plane.
            const glm::dvec3 t = glm::normalize(glm::cross(n, glm::dvec3(1.0, 0.0, 0.0)));
            SurfacePoint in, out;
            in.n = out.n = glm::vec3(n);
            in.p = glm::vec3(imp.position + (r - eps) * t);
            out.p = glm::vec3(imp.position + (r + eps) * t);
            value += std::abs(double(surface.evaluate(out)) - double(surface.evaluate(in)));
            gradient += glm::length(glm::dvec3(evaluateWithGradient(surface, out).gradient -
                                               evaluateWithGradient(surface, in).gradient));
            ++count;
        }
        for (const Impulse3D& imp : impulsesAround(solid, glm::dvec3(0.0), 1)) {
            const glm::dvec3 e = glm::normalize(glm::dvec3(0.2, 0.9, -0.4));
            solidValue += std::abs(double(solid.evaluate(glm::vec3(imp.position + (r + eps) * e))) -
                                   double(solid.evaluate(glm::vec3(imp.position + (r - eps) * e))));
        }
        ASSERT_GT(count, 20);
        value /= count;
        gradient /= count;
        solidValue /= count;
        const std::string name(toString(window));
        std::printf("  surface %s: mean step of value %.3g, of gradient %.3g; solid %.3g\n",
                    name.c_str(), value, gradient, solidValue);
        if (window == Window::Truncated) {
            EXPECT_GT(value, 3e-3) << name;
            EXPECT_GT(gradient, 1e-3) << name;
            EXPECT_GT(solidValue, 3e-3) << name;
        } else {
            EXPECT_LT(value, 1e-3) << name;
            EXPECT_LT(gradient, 2e-4) << name;
            EXPECT_LT(solidValue, 1e-3) << name;
        }
    }
}

// ---- SIMD against the scalar references

std::vector<glm::vec2> points2D(int count, float spread, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-spread, spread);
    std::vector<glm::vec2> out;
    for (int i = 0; i < count; ++i)
        out.emplace_back(pos(rng), pos(rng));
    return out;
}

// RMS of |fast - scalar| over points, against a scale.
struct Agreement {
    double err2 = 0.0, ref2 = 0.0;
    int n = 0;
    void add(double fast, double scalar) {
        err2 += (fast - scalar) * (fast - scalar);
        ref2 += scalar * scalar;
        ++n;
    }
    void add(glm::dvec3 fast, glm::dvec3 scalar) {
        err2 += glm::dot(fast - scalar, fast - scalar);
        ref2 += glm::dot(scalar, scalar);
        ++n;
    }
    double rmsErr() const { return std::sqrt(err2 / n); }
    double rmsRef() const { return std::sqrt(ref2 / n); }
};

// Value paths within 1e-4 sigma, gradients within 1e-4 of their RMS (a kernel windowed wrongly
// shows at 1e-2 and more): 2D point, row, filtered (disc gather and ellipse walk), value with
// gradient; surface, solid and sliced, unfiltered and filtered.
void expectSmoothSimdMatchesScalar(const std::string& target) {
    for (NoiseType mode : kModes) {
        const GaborParams p = smooth(modeParams(mode));
        const GaborNoise noise(p);
        const double sigma = std::sqrt(analyticVariance(p));
        const double r = noise.radius();
        const std::string name = target + " " + std::string(toString(mode));
        Agreement point, row;
        for (glm::vec2 x : points2D(150, 3000.0f, 3))
            point.add(noise.evaluate(x), noise.evaluateScalar(x));
        std::vector<float> values(90);
        const glm::vec2 start(-811.3f, 402.9f), step(0.7f, 0.0f);
        noise.evaluateRow(start, step, values);
        for (std::size_t i = 0; i < values.size(); ++i)
            row.add(values[i], noise.evaluateScalar(start + static_cast<float>(i) * step));
        EXPECT_LT(point.rmsErr(), 1e-4 * sigma) << name << " point";
        EXPECT_LT(row.rmsErr(), 1e-4 * sigma) << name << " row";
        const glm::dmat2 footprints[] = {glm::dmat2(0.0), glm::dmat2(0.1 * r, 0.0, 0.0, 0.1 * r),
                                         glm::dmat2(0.5 * r, 0.2 * r, -0.05 * r, 0.12 * r),
                                         glm::dmat2(2.0 * r, 0.0, 0.3 * r, 1.5 * r),
                                         glm::dmat2(3.0 * r, 0.0, 0.0, 0.02 * r)};
        for (const glm::dmat2& J : footprints) {
            const FootprintFilter fp(noise, J);
            Agreement value, gradValue, grad;
            for (glm::vec2 x : points2D(120, 3000.0f, 7)) {
                const float scalar = evaluateFilteredScalar(noise, x, fp);
                value.add(evaluateFiltered(noise, x, fp), scalar);
                const ValueGradient2 a = evaluateFilteredWithGradient(noise, x, fp);
                const ValueGradient2 b = evaluateFilteredWithGradientScalar(noise, x, fp);
                gradValue.add(a.value, scalar);
                grad.add(glm::dvec3(a.gradient, 0.0), glm::dvec3(b.gradient, 0.0));
            }
            const std::string where = name + " J00/r " + std::to_string(J[0][0] / r);
            EXPECT_LT(value.rmsErr(), 1e-4 * sigma) << where << " filtered";
            EXPECT_LT(gradValue.rmsErr(), 1e-4 * sigma) << where << " gradient's value";
            EXPECT_LT(grad.rmsErr(), 1e-4 * grad.rmsRef() + 1e-7) << where << " gradient";
        }
    }
    const PlaneBasis basis = planeBasis(glm::dvec3(0.3, -0.5, 0.81), glm::dvec3(0.7, -0.2, 0.4));
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> pos(-1500.0, 1500.0);
    std::vector<SurfacePoint> points;
    for (int i = 0; i < 80; ++i) {
        SurfacePoint s;
        s.p = glm::vec3(pos(rng) * basis.t + pos(rng) * basis.b + 0.1 * pos(rng) * basis.n);
        s.n = glm::vec3(basis.n);
        s.direction = glm::vec3(0.7f, -0.2f, 0.4f);
        points.push_back(s);
    }
    for (SurfaceMode mode : kSurfaceModes) {
        const GaborParams p = smooth(surfaceParams(mode));
        const SurfaceNoise noise(p);
        const double sigma = std::sqrt(analyticSurfaceVariance(p));
        glm::dvec3 dpdx, dpdy;
        footprint(basis, 0.7 * noise.radius(), 0.2 * noise.radius(), 1.1, dpdx, dpdy);
        Agreement value, filtered, grad, filteredGrad;
        for (const SurfacePoint& s : points) {
            value.add(noise.evaluate(s), noise.evaluateScalar(s));
            filtered.add(noise.evaluateFiltered(s, glm::vec3(dpdx), glm::vec3(dpdy)),
                         noise.evaluateFilteredScalar(s, glm::vec3(dpdx), glm::vec3(dpdy)));
            grad.add(glm::dvec3(evaluateWithGradient(noise, s).gradient),
                     glm::dvec3(evaluateWithGradientScalar(noise, s).gradient));
            filteredGrad.add(
                glm::dvec3(evaluateFilteredWithGradient(noise, s, glm::vec3(dpdx), glm::vec3(dpdy))
                               .gradient),
                glm::dvec3(
                    evaluateFilteredWithGradientScalar(noise, s, glm::vec3(dpdx), glm::vec3(dpdy))
                        .gradient));
        }
        const std::string name = target + " surface " + modeName(mode);
        EXPECT_LT(value.rmsErr(), 1e-4 * sigma) << name;
        EXPECT_LT(filtered.rmsErr(), 1e-4 * sigma) << name << " filtered";
        EXPECT_LT(grad.rmsErr(), 1e-4 * grad.rmsRef()) << name << " gradient";
        EXPECT_LT(filteredGrad.rmsErr(), 1e-4 * filteredGrad.rmsRef()) << name << " filtered grad";
    }
    for (NoiseType type : kSolidTypes) {
        SolidParams sp = solidParams(type);
        sp.noise.window = Window::Smooth;
        const SolidNoise noise(sp);
        const double sigma = std::sqrt(analyticSolidVariance(sp));
        glm::dvec3 dpdx, dpdy;
        footprint(basis, 0.7 * noise.radius(), 0.2 * noise.radius(), 1.1, dpdx, dpdy);
        Agreement value, sliced, grad;
        for (const SurfacePoint& s : points) {
            value.add(noise.evaluate(s.p), noise.evaluateScalar(s.p));
            sliced.add(noise.evaluateSliced(s, glm::vec3(dpdx), glm::vec3(dpdy)),
                       noise.evaluateSlicedScalar(s, glm::vec3(dpdx), glm::vec3(dpdy)));
            for (double scale : {0.0, 1.0}) {
                const glm::vec3 x(dpdx * scale), y(dpdy * scale);
                grad.add(glm::dvec3(evaluateSlicedWithGradient(noise, s, x, y).gradient),
                         glm::dvec3(evaluateSlicedWithGradientScalar(noise, s, x, y).gradient));
            }
        }
        const std::string name = target + " solid " + std::string(toString(type));
        EXPECT_LT(value.rmsErr(), 1e-4 * sigma) << name;
        EXPECT_LT(sliced.rmsErr(), 1e-4 * sigma) << name << " sliced";
        EXPECT_LT(grad.rmsErr(), 1e-4 * grad.rmsRef()) << name << " sliced gradient";
    }
}

TEST(WindowSimd, EveryCompiledTargetMatchesTheScalarReferences) {
    const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
    ASSERT_FALSE(targets.empty());
    for (std::int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        expectSmoothSimdMatchesScalar(hwy::TargetName(target));
    }
    hwy::SetSupportedTargetsForTest(0);
}

// The smooth kernel keeps none of the truncated one's step: at J = 0 filtered evaluation is the
// unfiltered smooth noise, and a kernel's window reaches zero exactly where its cut is.
TEST(WindowSimd, ZeroFootprintIsTheUnfilteredSmoothNoise) {
    const GaborNoise noise(smooth(isotropicParams()));
    for (glm::vec2 x : points2D(50, 500.0f, 9)) {
        EXPECT_EQ(evaluateFiltered(noise, x, glm::mat2(0.0f)), noise.evaluate(x));
    }
}

// ---- the filtered approximation

// The smooth noise filtered by brute force: the footprint's Gaussian (covariance sigma_p^2 J J^T)
// integrated against the unfiltered smooth noise on a grid in its eigenbasis out to 4.5 sd, nodes
// at most 1 noise unit (1/16 of a period at F0 = 1/16) and half an sd apart.
double bruteForceFiltered(const GaborNoise& noise, glm::vec2 x, const glm::dmat2& J) {
    const glm::dmat2 S = footprintCovariance(J, 0.5);
    const double mid = 0.5 * (S[0][0] + S[1][1]), half = 0.5 * (S[0][0] - S[1][1]);
    const double spread = std::hypot(half, S[1][0]);
    const double l1 = mid + spread, l2 = std::max(0.0, mid - spread);
    const double angle = 0.5 * std::atan2(2.0 * S[1][0], S[0][0] - S[1][1]);
    const glm::dvec2 e1(std::cos(angle), std::sin(angle)), e2(-e1.y, e1.x);
    const double s1 = std::sqrt(l1), s2 = std::sqrt(l2);
    auto nodes = [](double sd) {
        return sd > 0.0 ? std::max(1, static_cast<int>(std::ceil(4.5 / std::min(0.5, 1.0 / sd))))
                        : 0;
    };
    const int n1 = nodes(s1), n2 = nodes(s2);
    double sum = 0.0, weight = 0.0;
    for (int j = -n2; j <= n2; ++j) {
        const double u2 = n2 > 0 ? 4.5 * j / n2 : 0.0;
        for (int i = -n1; i <= n1; ++i) {
            const double u1 = n1 > 0 ? 4.5 * i / n1 : 0.0;
            const double g = std::exp(-0.5 * (u1 * u1 + u2 * u2));
            const glm::dvec2 y = u1 * s1 * e1 + u2 * s2 * e2;
            sum += g * noise.evaluate(glm::vec2(glm::dvec2(x) + y));
            weight += g;
        }
    }
    return sum / weight;
}

// The approximation of docs/relief.md (the Gaussian filtered exactly, then the smooth window of
// the filtered kernel's own 5% ellipse) against the brute-force filtered smooth noise, relative to
// the unfiltered smooth noise's sigma, over footprints 0.01 r to 2 r (round, and 1 r by 0.1 r).
// The bounds are the measured figures (printed) with a margin of 1.3 to 5; the truncated window's
// filtered closed form (of the untruncated Gaussian) against its brute force is printed beside.
TEST(WindowFiltering, ApproximationIsWithinItsMeasuredBound) {
    struct Bound {
        double scale, aspect, rms, max;
    };
    // Measured (isotropic, anisotropic): RMS 0.0002 / max 0.0006 at 0.01 r, 0.018 / 0.045 at
    // 0.1 r, 0.073 / 0.134 at 0.3 r, 0.048 / 0.105 at 1 r, 0.030 / 0.080 at 2 r, 0.110 / 0.297 at
    // 1 r x 0.1 r (docs/relief.md discusses why it grows, and the closed form that would not).
    const Bound bounds[] = {{0.01, 1.0, 0.001, 0.003}, {0.1, 1.0, 0.025, 0.065},
                            {0.3, 1.0, 0.1, 0.18},     {1.0, 1.0, 0.07, 0.15},
                            {2.0, 1.0, 0.045, 0.12},   {1.0, 0.1, 0.15, 0.4}};
    for (NoiseType mode : {NoiseType::Isotropic, NoiseType::Anisotropic}) {
        for (Window window : {Window::Smooth, Window::Truncated}) {
            GaborParams p = modeParams(mode);
            p.window = window;
            const GaborNoise noise(p);
            const double sigma = std::sqrt(analyticVariance(p));
            const double r = noise.radius();
            for (const Bound& b : bounds) {
                const double c = std::cos(0.4), s = std::sin(0.4);
                const glm::dmat2 J = b.scale * r * glm::dmat2(c, s, -b.aspect * s, b.aspect * c);
                const FootprintFilter fp(noise, J);
                double err2 = 0.0, maxErr = 0.0, ref2 = 0.0;
                const std::vector<glm::vec2> xs = points2D(b.scale > 1.5 ? 12 : 24, 3000.0f, 21);
                for (glm::vec2 x : xs) {
                    const double ref = bruteForceFiltered(noise, x, J);
                    const double e = std::abs(evaluateFiltered(noise, x, fp) - ref) / sigma;
                    err2 += e * e;
                    ref2 += ref * ref / (sigma * sigma);
                    maxErr = std::max(maxErr, e);
                }
                const double rms = std::sqrt(err2 / xs.size());
                std::printf(
                    "  %s %s footprint %.2f r x %.2f: filtered sd %.3f sigma, error RMS "
                    "%.4f max %.4f sigma\n",
                    std::string(toString(mode)).c_str(), std::string(toString(window)).c_str(),
                    b.scale, b.aspect, std::sqrt(ref2 / xs.size()), rms, maxErr);
                if (window == Window::Smooth) {
                    EXPECT_LT(rms, b.rms) << toString(mode) << " " << b.scale << " " << b.aspect;
                    EXPECT_LT(maxErr, b.max) << toString(mode) << " " << b.scale << " " << b.aspect;
                }
            }
        }
    }
}

// ---- variance and spectrum

// Sample variance of 8 seeds of a 96 x 96 grid, spacing 0.93 r (nearly independent samples:
// about 60000 effective, a relative sd below 1%), against analyticVariance: 3%.
TEST(WindowVariance, SmoothNoiseMatchesItsAnalyticVariance) {
    for (NoiseType mode : kModes) {
        GaborParams p = smooth(modeParams(mode));
        const double d = 0.93 * kernelRadius(p.a);
        double ratio = 0.0;
        for (int s = 0; s < 8; ++s) {
            p.seed = 1u + static_cast<std::uint32_t>(s) * 0x9e3779b1u;
            const GaborNoise noise(p);
            const Moments m =
                moments(sampleGrid(noise, glm::dvec2(-44.6 * d, -44.8 * d), d, 96, 96));
            ratio += m.variance / analyticVariance(p) / 8.0;
        }
        // The window takes about 60% of the kernel's energy: a formula that ignored it fails.
        const double truncated = analyticVariance(modeParams(mode));
        std::printf("  %s smooth: variance / analytic = %.4f, smooth / truncated analytic = %.3f\n",
                    std::string(toString(mode)).c_str(), ratio, analyticVariance(p) / truncated);
        EXPECT_NEAR(ratio, 1.0, 0.03) << toString(mode);
        EXPECT_LT(analyticVariance(p), 0.6 * truncated) << toString(mode);
    }
}

// Surface (on a plane), solid, and filtered 2D and sliced variances, the same way.
TEST(WindowVariance, SurfaceSolidAndFilteredMatchTheirAnalyticVariances) {
    const GaborParams p = smooth(isotropicParams());
    const double r = kernelRadius(p.a);
    const glm::dmat2 J(0.5 * r, 0.2 * r, -0.05 * r, 0.12 * r);
    const PlaneBasis basis = planeBasis(glm::dvec3(0.3, -0.5, 0.81), glm::dvec3(0.7, -0.2, 0.4));
    glm::dvec3 dpdx, dpdy;
    footprint(basis, 0.6 * r, 0.2 * r, 0.7, dpdx, dpdy);
    SolidParams sp = solidParams(NoiseType::Isotropic);
    sp.noise.window = Window::Smooth;
    double v2 = 0.0, vf = 0.0, vs = 0.0, vsurf = 0.0, vsurfFiltered = 0.0, vsliced = 0.0;
    int n = 0;
    for (int s = 0; s < 4; ++s) {
        GaborParams ps = p;
        ps.seed = 7u + static_cast<std::uint32_t>(s) * 0x9e3779b1u;
        sp.noise.seed = ps.seed;
        const GaborNoise noise(ps);
        const FootprintFilter fp(noise, J);
        const SurfaceNoise surface(ps);
        const SolidNoise solid(sp);
        for (int j = 0; j < 110; ++j) {
            for (int i = 0; i < 110; ++i) {
                const double u = (i - 55) * 1.1 * r + 0.3, w = (j - 55) * 1.1 * r - 0.7;
                const glm::vec2 x(static_cast<float>(u), static_cast<float>(w));
                SurfacePoint q;
                q.p = glm::vec3(u * basis.t + w * basis.b + 3.0 * basis.n);
                q.n = glm::vec3(basis.n);
                v2 += std::pow(noise.evaluate(x), 2);
                vf += std::pow(evaluateFiltered(noise, x, fp), 2);
                vs += std::pow(solid.evaluate(q.p), 2);
                vsurf += std::pow(surface.evaluate(q), 2);
                vsurfFiltered +=
                    std::pow(surface.evaluateFiltered(q, glm::vec3(dpdx), glm::vec3(dpdy)), 2);
                vsliced += std::pow(solid.evaluateSliced(q, glm::vec3(dpdx), glm::vec3(dpdy)), 2);
                ++n;
            }
        }
    }
    const glm::dvec3 nn = basis.n, dir(0.7, -0.2, 0.4);
    EXPECT_NEAR(v2 / n / analyticVariance(p), 1.0, 0.03) << "2D";
    EXPECT_NEAR(vf / n / analyticFilteredVariance(p, J), 1.0, 0.03) << "2D filtered";
    EXPECT_NEAR(vs / n / analyticSolidVariance(sp), 1.0, 0.03) << "solid";
    EXPECT_NEAR(vsurf / n / analyticSurfaceVariance(p), 1.0, 0.03) << "surface";
    EXPECT_NEAR(vsurfFiltered / n / analyticSurfaceVariance(p, nn, dir, dpdx, dpdy), 1.0, 0.03)
        << "surface filtered";
    EXPECT_NEAR(vsliced / n / analyticSlicedVariance(sp, nn, dpdx, dpdy), 1.0, 0.03) << "sliced";
    EXPECT_NEAR(analyticSurfaceVariance(p, nn, dir, glm::dvec3(0.0), glm::dvec3(0.0)),
                analyticSurfaceVariance(p), 1e-9 * analyticSurfaceVariance(p));
}

// The periodogram of a smooth noise tile against analyticSpectrum, ring by ring: the window
// spreads the spectrum (its kernel is narrower than the Gaussian), and a spectrum that ignored
// it would miss the rings far from F0 by a factor of several.
TEST(WindowSpectrum, PeriodogramMatchesTheAnalyticSpectrum) {
    const GaborParams p = smooth(isotropicParams());
    const GaborNoise noise(p);
    const int side = 256;
    const double pixelsPerUnit = 0.5;
    const int bins = 16;
    std::vector<double> measured(bins, 0.0);
    const int tiles = 6;
    for (int t = 0; t < tiles; ++t) {
        std::vector<float> tile(static_cast<std::size_t>(side) * side);
        for (int j = 0; j < side; ++j) {
            noise.evaluateRow(
                glm::vec2(5000.0f * t, 3000.0f * t + j / pixelsPerUnit),
                glm::vec2(1.0f / pixelsPerUnit, 0.0f),
                std::span<float>(tile.data() + static_cast<std::size_t>(j) * side, side));
        }
        const std::vector<double> ring =
            radialAverage(measureSpectrum(tile, side, side, pixelsPerUnit), bins);
        for (int b = 0; b < bins; ++b)
            measured[b] += ring[b] / tiles;
    }
    const std::vector<double> analytic =
        radialAverage(analyticSpectrumImage(p, side, side, pixelsPerUnit), bins);
    const std::vector<double> gaussian =
        radialAverage(analyticSpectrumImage(isotropicParams(), side, side, pixelsPerUnit), bins);
    const double peak = *std::max_element(analytic.begin(), analytic.end());
    for (int b = 1; b < bins; ++b) {
        // Rings above 2% of the peak, where the periodogram's average over a ring of many bins and
        // 6 tiles has a relative sd of a few %: 15%.
        if (analytic[b] < 0.02 * peak) continue;
        EXPECT_NEAR(measured[b] / analytic[b], 1.0, 0.15) << "ring " << b;
    }
    // The window widens the spectrum: far from F0 it holds several times the Gaussian's power.
    EXPECT_GT(analytic[bins - 2] / analytic[4], 3.0 * gaussian[bins - 2] / gaussian[4]);
}

}  // namespace
}  // namespace gabor::test
