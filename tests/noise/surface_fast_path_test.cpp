// The SIMD paths of surface, sliced and solid noise against their scalar references, on every
// Highway target compiled in and supported by this CPU. Both walk the same cells and cut with
// the same float operations, so they visit, draw and keep the same impulses (the statistics must
// agree exactly); values differ by the rounding of exp, cos, sin and of the summation order,
// about 1e-6 of sigma. The tolerance, 1e-4 sigma, is far below what a dropped or misplaced
// kernel (0.05 to 1 times K) would show.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include <glm/glm.hpp>
#include <hwy/targets.h>

#include "gabor/solid_noise.h"
#include "gabor/surface_noise.h"
#include "surface_test_util.h"

namespace gabor::test {
namespace {

struct Query {
    SurfacePoint s;
    glm::vec3 dpdx, dpdy;
};

// Points far from and near the origin (negative cells included), random normals, and
// footprints from tiny to several r (the largest ones walk more than one batch of cells).
std::vector<Query> queries(double r) {
    std::mt19937 rng(21);
    std::uniform_real_distribution<float> pos(-3000.0f, 3000.0f), unit(-1.0f, 1.0f),
        scale(0.0f, 1.0f);
    std::vector<Query> out;
    for (int i = 0; i < 120; ++i) {
        Query q;
        const float spread = i % 3 == 0 ? 30.0f : 3000.0f;
        q.s.p = (spread / 3000.0f) * glm::vec3(pos(rng), pos(rng), pos(rng));
        q.s.n = glm::vec3(unit(rng), unit(rng), unit(rng));
        q.s.direction = glm::vec3(0.7f, -0.2f, 0.4f);
        const float s = static_cast<float>(r) * (i % 4 == 0 ? 3.0f : 0.6f) * scale(rng);
        q.dpdx = s * glm::vec3(unit(rng), unit(rng), unit(rng));
        q.dpdy = s * scale(rng) * glm::vec3(unit(rng), unit(rng), unit(rng));
        out.push_back(q);
    }
    return out;
}

double worstSeen = 0.0;

void compare(float fast, float scalar, double sigma, const char* what, const std::string& mode,
             const char* target, double tolerance = 1e-4) {
    const double d = std::abs(double(fast) - scalar) / sigma;
    worstSeen = std::max(worstSeen, d);
    EXPECT_LT(d, tolerance) << target << " " << what << " " << mode << ": fast " << fast
                       << ", scalar " << scalar;
}

// The same kernels kept; the fast path may visit fewer cells (and so draw fewer impulses): for
// small supports it tests the box of cells against the ball and all three slabs in lanes, where
// the scalar walk skips the slabs of a round support (there they cost it more than they save).
void expectSameStats(const FilterStats& a, const FilterStats& b, const char* target) {
    EXPECT_EQ(a.mode, b.mode) << target;
    EXPECT_LE(a.cells, b.cells) << target;
    EXPECT_LE(a.impulses, b.impulses) << target;
    EXPECT_EQ(a.kernels, b.kernels) << target;
}

TEST(SurfaceFastPath, EveryCompiledTargetMatchesScalar) {
    const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
    ASSERT_FALSE(targets.empty());
    for (std::int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        const char* name = hwy::TargetName(target);
        for (SurfaceMode mode : kSurfaceModes) {
            GaborParams p = surfaceParams(mode);
            p.impulsesPerKernel = 16;
            const SurfaceNoise noise(p);
            const double sigma = std::sqrt(analyticSurfaceVariance(p));
            for (const Query& q : queries(noise.radius())) {
                compare(noise.evaluate(q.s), noise.evaluateScalar(q.s), sigma, "surface",
                        modeName(mode), name);
                FilterStats fast, scalar;
                const float a = noise.evaluateFiltered(q.s, q.dpdx, q.dpdy, {}, &fast);
                const float b = noise.evaluateFilteredScalar(q.s, q.dpdx, q.dpdy, {}, &scalar);
                compare(a, b, sigma, "filtered surface", modeName(mode), name);
                expectSameStats(fast, scalar, name);
            }
        }
        for (NoiseType type : kSolidTypes) {
            SolidParams sp = solidParams(type);
            sp.noise.impulsesPerKernel = 16;
            const SolidNoise noise(sp);
            const double sigma = std::sqrt(analyticSolidVariance(sp));
            for (const Query& q : queries(noise.radius())) {
                compare(noise.evaluate(q.s.p), noise.evaluateScalar(q.s.p), sigma, "solid",
                        std::string(toString(type)), name);
                FilterStats fast, scalar;
                const float a = noise.evaluateSliced(q.s, q.dpdx, q.dpdy, {}, &fast);
                const float b = noise.evaluateSlicedScalar(q.s, q.dpdx, q.dpdy, {}, &scalar);
                compare(a, b, sigma, "sliced", std::string(toString(type)), name);
                expectSameStats(fast, scalar, name);
            }
        }
    }
    hwy::SetSupportedTargetsForTest(0);
    std::printf("  %zu targets; worst |fast - scalar| = %.2g sigma\n", targets.size(), worstSeen);
}

// The default (64 impulses), on the chosen target only: more impulses per cell, so every lane
// count of the draw blocks is exercised.
TEST(SurfaceFastPath, DefaultImpulsesMatchScalar) {
    for (SurfaceMode mode : kSurfaceModes) {
        const GaborParams p = surfaceParams(mode);
        const SurfaceNoise noise(p);
        const double sigma = std::sqrt(analyticSurfaceVariance(p));
        for (const Query& q : queries(noise.radius())) {
            compare(noise.evaluate(q.s), noise.evaluateScalar(q.s), sigma, "surface",
                    modeName(mode), "default");
        }
    }
}

// A normal parallel to an impulse's random vector v makes that kernel's in-plane direction
// undefined; its weight |v_t| is 0 there, and neither path may let the undefined phase through
// (a NaN would poison the whole sum). There |v_t| = sqrt(|v|^2 - (v.n)^2) is float rounding,
// up to sqrt(2^-24) = 2.4e-4 of |v|, and its value differs between the paths (their v come from
// different sin/cos roundings): the one kernel may differ by that times K |w|, so the tolerance
// here is 1e-3 sigma (still far below the O(K) jump a mishandled kernel would cause).
TEST(SurfaceFastPath, ImpulseParallelToTheNormalIsHarmless) {
    for (SurfaceMode mode : {SurfaceMode::Isotropic, SurfaceMode::BandLimitedFull}) {
        const GaborParams p = surfaceParams(mode);
        const SurfaceNoise noise(p);
        const double sigma = std::sqrt(analyticSurfaceVariance(p));
        const glm::dvec3 x(123.4, -56.7, 89.0);
        int tried = 0;
        for (const Impulse3D& imp : impulsesAround(noise, x, 1)) {
            if (glm::length(x - imp.position) >= noise.radius() || tried == 40) continue;
            ++tried;
            for (double sign : {1.0, -1.0}) {
                const SurfacePoint s{glm::vec3(x), glm::vec3(sign * imp.direction),
                                     glm::vec3(0.0f)};
                const float fast = noise.evaluate(s), scalar = noise.evaluateScalar(s);
                ASSERT_TRUE(std::isfinite(fast));
                ASSERT_TRUE(std::isfinite(scalar));
                compare(fast, scalar, sigma, "parallel", modeName(mode), "default", 1e-3);
                const glm::vec3 d(0.3f, 0.1f, -0.2f);
                const float f1 = noise.evaluateFiltered(s, d, 0.5f * d);
                const float f2 = noise.evaluateFilteredScalar(s, d, 0.5f * d);
                ASSERT_TRUE(std::isfinite(f1));
                compare(f1, f2, sigma, "parallel filtered", modeName(mode), "default", 1e-3);
            }
        }
        EXPECT_EQ(tried, 40);
    }
}

}  // namespace
}  // namespace gabor::test
