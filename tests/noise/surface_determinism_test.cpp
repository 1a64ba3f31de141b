// Surface, sliced and solid noise: the evaluators against an independent double-precision sum
// over cellImpulses(), determinism (same parameters, same values, on any thread), seeds, and
// parameter validation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <glm/glm.hpp>

#include "gabor/solid_noise.h"
#include "gabor/surface_noise.h"
#include "surface_test_util.h"

namespace gabor::test {
namespace {

const glm::dvec3 kField(-0.3, 1.0, 0.45);

struct Query {
    SurfacePoint s;
    glm::vec3 dpdx, dpdy;
};

std::vector<Query> queries(int n, double r, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-2000.0f, 2000.0f), unit(-1.0f, 1.0f);
    std::vector<Query> out;
    for (int i = 0; i < n; ++i) {
        Query q;
        q.s.p = glm::vec3(pos(rng), pos(rng), pos(rng));
        q.s.n = glm::vec3(unit(rng), unit(rng), unit(rng) + 0.1f);
        q.s.direction = glm::vec3(kField);
        const float s = static_cast<float>(r) * 0.5f;
        q.dpdx = s * glm::vec3(unit(rng), unit(rng), unit(rng));
        q.dpdy = 0.3f * s * glm::vec3(unit(rng), unit(rng), unit(rng));
        out.push_back(q);
    }
    return out;
}

// The scalar and fast evaluators against sum over the impulses cellImpulses() lists within r of
// the point, in double: the same to float rounding (1e-4 sigma), except where an impulse lies
// within rounding of the cut (none does at these points: the test would show a 5% jump).
TEST(SurfaceDeterminism, EvaluatorsMatchASumOverCellImpulses) {
    forEachSurfaceAndSolidNoise([&](const auto& noise, double sigma, const std::string& name) {
        const double r = noise.radius();
        double worst = 0.0;
        // One set of queries for the surface modes, another for the solid types.
        for (const Query& q : queries(40, r, kIsSurface<decltype(noise)> ? 5 : 6)) {
            const glm::dvec3 x(q.s.p);
            const PlaneBasis f = planeBasis(glm::dvec3(q.s.n), kField);
            double reference = 0.0;
            for (const Impulse3D& imp : impulsesAround(noise, x, 1)) {
                if (glm::length(x - imp.position) < r) reference += kernelAt(noise, imp, x, f);
            }
            worst = std::max(worst, std::abs(unfilteredScalarAt(noise, q.s) - reference) / sigma);
            worst = std::max(worst, std::abs(unfilteredAt(noise, q.s) - reference) / sigma);
        }
        EXPECT_LT(worst, 1e-4) << name;
    });
}

// Every evaluator of one instance, run by 4 threads at once over the same points, gives the
// values one thread gives alone, bit for bit; so does a second instance with the same params.
TEST(SurfaceDeterminism, SameValuesOnEveryThreadAndInstance) {
    const GaborParams p = surfaceParams(SurfaceMode::BandLimitedPartial);
    const SurfaceNoise surface(p);
    const SolidNoise solid(solidParams(NoiseType::Isotropic));
    const std::vector<Query> qs = queries(300, surface.radius(), 7);
    auto run = [&](const SurfaceNoise& sn, const SolidNoise& so) {
        std::vector<float> out;
        for (const Query& q : qs) {
            out.push_back(sn.evaluate(q.s));
            out.push_back(sn.evaluateFiltered(q.s, q.dpdx, q.dpdy));
            out.push_back(so.evaluate(q.s.p));
            out.push_back(so.evaluateSliced(q.s, q.dpdx, q.dpdy));
        }
        return out;
    };
    const std::vector<float> alone = run(surface, solid);
    std::vector<std::vector<float>> results(4);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
        threads.emplace_back([&, t] { results[t] = run(surface, solid); });
    }
    for (std::thread& t : threads)
        t.join();
    for (const std::vector<float>& r : results)
        EXPECT_EQ(r, alone);
    const SurfaceNoise surface2(p);
    const SolidNoise solid2(solidParams(NoiseType::Isotropic));
    EXPECT_EQ(run(surface2, solid2), alone);
}

TEST(SurfaceDeterminism, SeedsGiveIndependentPatterns) {
    GaborParams p = surfaceParams(SurfaceMode::Isotropic);
    const SurfaceNoise a(p);
    p.seed = 2;
    const SurfaceNoise b(p);
    p.seeding = Seeding::Paper;
    const SurfaceNoise c(p);
    double saa = 0.0, sbb = 0.0, sab = 0.0, sac = 0.0, scc = 0.0;
    // Points 2r apart: independent samples, so the correlation's standard error is 1/sqrt(N).
    const double spacing = 2.0 * a.radius();
    int n = 0;
    for (int j = 0; j < 40; ++j) {
        for (int i = 0; i < 40; ++i, ++n) {
            const SurfacePoint s{glm::vec3(spacing * i, spacing * j, 3.0),
                                 glm::vec3(0.2f, 0.1f, 1.0f), glm::vec3(0.0f)};
            const double va = a.evaluate(s), vb = b.evaluate(s), vc = c.evaluate(s);
            saa += va * va;
            sbb += vb * vb;
            scc += vc * vc;
            sab += va * vb;
            sac += va * vc;
        }
    }
    // 4 standard errors of a correlation over 1600 independent points.
    EXPECT_LT(std::abs(sab / std::sqrt(saa * sbb)), 4.0 / std::sqrt(n));
    EXPECT_LT(std::abs(sac / std::sqrt(saa * scc)), 4.0 / std::sqrt(n));
}

TEST(SurfaceDeterminism, InvalidParamsThrowOneLine) {
    GaborParams bad;
    bad.a = -1.0;
    EXPECT_THROW({ SurfaceNoise n(bad); }, std::invalid_argument);
    try {
        SurfaceNoise n(bad);
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), validateParams(bad));
    }
    SolidParams sp = solidParams(NoiseType::Anisotropic);
    sp.direction = glm::dvec3(0.0);
    EXPECT_EQ(validateSolidParams(sp), "direction = (0, 0, 0): must be finite and non-zero");
    EXPECT_THROW({ SolidNoise n(sp); }, std::invalid_argument);
    sp.direction = glm::dvec3(std::nan(""), 1.0, 0.0);
    EXPECT_NE(validateSolidParams(sp), "");
    // Only anisotropic noise reads the direction.
    sp.noise.type = NoiseType::Isotropic;
    EXPECT_EQ(validateSolidParams(sp), "");
    sp = solidParams(NoiseType::BandLimited);
    sp.noise.w0Max = 2.0;
    EXPECT_EQ(validateSolidParams(sp),
              "w0-range = [0, 2]: solid noise draws its kernel directions over the whole sphere, "
              "so the range must span 2 pi");
    sp.noise.K = std::nan("");
    EXPECT_EQ(validateSolidParams(sp), validateParams(sp.noise));
    sp = solidParams(NoiseType::Anisotropic);
    sp.direction = glm::dvec3(0.0);
    for (const std::string& m : {validateSolidParams(sp), validateParams(bad)}) {
        EXPECT_EQ(m.find('\n'), std::string::npos);
    }
}

}  // namespace
}  // namespace gabor::test
