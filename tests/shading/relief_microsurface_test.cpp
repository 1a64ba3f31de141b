// Relief as a microsurface and its roughness transfer (docs/relief.md): the Beckmann pieces
// against their definitions, the bumps' projected-area and masking weight against Smith's
// normalisation over Gaussian slopes, and the transferred lobe against the mean of the base lobe
// over Gaussian bumps so weighted, at grazing angles where the GGX transfer alone was wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "hemisphere_quadrature.h"
#include "sampling/sampler.h"
#include "sampling/sampling.h"
#include "shading/beckmann.h"
#include "shading/bsdf.h"
#include "shading/relief_microsurface.h"

namespace gabortrace {
namespace {

using test::direction;
using test::integrateHemisphere;

// A viewer at `elevation` radians above the plane z = 0, on the -x side.
glm::vec3 viewFrom(double elevation) {
    return {static_cast<float>(-std::cos(elevation)), 0.0f,
            static_cast<float>(std::sin(elevation))};
}

// The unit normal of a height field of slope (sx, sy): normalize(-sx, -sy, 1).
glm::vec3 bumpNormal(double sx, double sy) {
    return glm::normalize(glm::vec3(static_cast<float>(-sx), static_cast<float>(-sy), 1.0f));
}

TEST(Beckmann, NdfIsAreaNormalisedAndLambdaIsSmithsForIt) {
    for (float alpha : {0.05f, 0.16f, 0.5f}) {
        SCOPED_TRACE(alpha);
        const double area = integrateHemisphere(
            [&](const glm::vec3& h) { return beckmann::ndf(h.z, alpha) * h.z; }, 2048, 64);
        EXPECT_NEAR(area, 1.0, 2e-3);
        // Smith: the projected area of the visible normals is that of the plane,
        // int D(m) max(0, wo.m) dm = (1 + Lambda(wo)) wo.z, at grazing angles too.
        for (float mu : {0.03f, 0.2f, 0.7f}) {
            SCOPED_TRACE(mu);
            const glm::vec3 wo = direction(mu, 0.3f);
            const double projected = integrateHemisphere(
                [&](const glm::vec3& m) {
                    return beckmann::ndf(m.z, alpha) * std::max(0.0f, glm::dot(wo, m));
                },
                2048, 256);
            EXPECT_NEAR(projected / ((1.0 + beckmann::lambda(mu, alpha)) * mu), 1.0, 5e-3);
        }
    }
}

TEST(Beckmann, SampledNormalsFollowTheNdfAndThePdfIntegratesToTheirShare) {
    const float alpha = 0.16f;
    // Sampled slopes: tan^2 theta is exponential with mean alpha^2.
    double tan2 = 0.0;
    const int n = 1 << 16;
    for (int s = 0; s < n; ++s) {
        PixelSampler rng(3, 1, static_cast<std::uint32_t>(s), 5);
        const glm::vec3 h = beckmann::sampleNormal(alpha, rng.next2D());
        tan2 += (1.0 - h.z * h.z) / (h.z * h.z);
    }
    EXPECT_NEAR(tan2 / n / (alpha * alpha), 1.0, 0.02);
    // The reflection density integrates to the share of sampled normals whose mirror direction
    // stays above the surface (all of them seen from overhead).
    const double overhead = integrateHemisphere([&](const glm::vec3& wi) {
        return beckmann::reflectionPdf({0.0f, 0.0f, 1.0f}, wi, alpha);
    });
    EXPECT_NEAR(overhead, 1.0, 5e-3);
}

TEST(ReliefMicrosurface, MeanWeightOverGaussianBumpsIsOneTowardTheNormal) {
    // Toward the normal nothing is shadowed, so the weights' mean over the bumps' area is the
    // visible projected area over the plane's: 1, from overhead down to 2 degrees above the
    // horizon (where 42% of the bumps face away and the rest count up to 10 times). A weight
    // without the area term, or GGX's Lambda for these Gaussian slopes, is 30% to 2x off there.
    const double variance = 0.0274;  // scenes/relief.gltf's ground: slopes' RMS 0.166
    const double sigma = std::sqrt(variance / 2.0);
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    for (double degrees : {2.0, 5.0, 20.0, 60.0, 89.0}) {
        SCOPED_TRACE(degrees);
        const glm::vec3 wo = viewFrom(degrees * M_PI / 180.0);
        std::mt19937 rng(7);
        std::normal_distribution<double> slope(0.0, sigma);
        double sum = 0.0;
        int hidden = 0;
        const int count = 400000;
        for (int k = 0; k < count; ++k) {
            const double sx = slope(rng), sy = slope(rng);
            const ReliefMicrosurface facet(wo, n, bumpNormal(sx, sy), static_cast<float>(variance));
            hidden += !facet.visible();
            sum += facet.weight(n);
        }
        EXPECT_NEAR(sum / count, 1.0, 0.015);
        if (degrees == 2.0) {
            EXPECT_GT(hidden, count / 3);
        }
    }
    // No relief: weight 1, and every facet visible.
    const ReliefMicrosurface flat(viewFrom(0.1), n, bumpNormal(0.3, 0.0), 0.0f);
    EXPECT_TRUE(flat.visible());
    EXPECT_EQ(flat.weight(direction(0.2f, 1.0f)), 1.0f);
}

// The glossy dielectric of scenes/relief.gltf's ground without its (dark) diffuse base.
BsdfInputs glossyDielectric(float roughness, float reliefShare) {
    BsdfInputs in;
    in.baseColor = glm::vec3(0.0f);
    in.metallic = 0.0f;
    in.roughness = roughness;
    in.reliefShare = reliefShare;
    return in;
}

TEST(ReliefMicrosurface, TransferredLobeIsTheMeanOfTheBaseLobeOverTheWeightedBumps) {
    // A sun's glint (f cos toward a direction) on Gaussian bumps of the ground's slope variance
    // over its roughness 0.12, averaged over the bumps as the unfiltered render does (each bump
    // the base lobe in its own frame, times the microsurface weight), against the filtered
    // render's one lobe: alpha^2 = alpha0^2 + variance, that share Beckmann. From 1 degree
    // above the horizon (the far band) to 30; the GGX transfer alone is 2 to 2.6 times too
    // bright at 1 to 4 degrees here.
    const double variance = 0.0274, sigma = std::sqrt(variance / 2.0);
    const float r0 = 0.12f, a0 = r0 * r0;
    const float a2 = a0 * a0 + static_cast<float>(variance);
    const GltfBsdf base(glossyDielectric(r0, 0.0f));
    const GltfBsdf transferred(glossyDielectric(std::sqrt(std::sqrt(a2)), variance / a2));
    const GltfBsdf ggxOnly(glossyDielectric(std::sqrt(std::sqrt(a2)), 0.0f));
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    const glm::vec3 sun = glm::normalize(glm::vec3(0.93f, 0.1f, 0.28f));  // 16 degrees up, ahead
    double worstGgx = 0.0;
    for (double degrees : {1.0, 2.0, 4.0, 10.0, 30.0}) {
        SCOPED_TRACE(degrees);
        const glm::vec3 wo = viewFrom(degrees * M_PI / 180.0);
        // Plain Monte Carlo over the Gaussian slopes: 2 million bumps meet the base lobe's
        // narrow peak some 15000 times.
        std::mt19937 rng(11);
        std::normal_distribution<double> slope(0.0, sigma);
        double sum = 0.0;
        const int count = 1 << 21;
        for (int k = 0; k < count; ++k) {
            const glm::vec3 m = bumpNormal(slope(rng), slope(rng));
            const ReliefMicrosurface facet(wo, n, m, static_cast<float>(variance));
            if (!facet.visible()) continue;
            const Frame f = Frame::fromNormal(m);
            const glm::vec3 wi = f.toLocal(sun);
            if (wi.z <= 0.0f) continue;
            sum += base.eval(f.toLocal(wo), wi).g * wi.z * facet.weight(sun);
        }
        const double bumps = sum / count;
        const double lobe = transferred.eval(wo, sun).g * sun.z;
        // Measured: 0.90 at 1 degree, 0.93 at 2, 0.96 at 4, 0.98 at 10, 1.00 at 30 (the
        // convolution of the base's GGX with the Gaussian bumps is not quite Beckmann: more
        // of it in the tails, which grazing views weight up; docs/relief.md).
        EXPECT_NEAR(lobe / bumps, 1.0, degrees < 3.0 ? 0.12 : 0.05);
        worstGgx = std::max(worstGgx, std::abs(ggxOnly.eval(wo, sun).g * sun.z / bumps - 1.0));
    }
    EXPECT_GT(worstGgx, 0.5);  // what the test guards against
}

TEST(ReliefMicrosurface, BeckmannShareKeepsSamplesConsistentWithEvalAndPdf) {
    const GltfBsdf bsdf(glossyDielectric(0.4f, 0.9f));
    const glm::vec3 wo = direction(0.08f, 0.4f);
    int valid = 0;
    double sampledMass = 0.0;
    for (int s = 0; s < 4096; ++s) {
        PixelSampler rng(5, 2, static_cast<std::uint32_t>(s), 9);
        const BsdfSample bs = bsdf.sample(wo, rng.next2D());
        if (!bs.valid) continue;
        ++valid;
        ASSERT_NEAR(bs.pdf, bsdf.pdf(wo, bs.wi), 1e-4f * bs.pdf);
        const glm::vec3 expected = bsdf.eval(wo, bs.wi) * (bs.wi.z / bs.pdf);
        ASSERT_NEAR(bs.weight.g, expected.g, 1e-4f * expected.g + 1e-7f);
        sampledMass += 1.0;
    }
    EXPECT_GT(valid, 2048);
    // The density integrates to at most 1 (samples below the horizon are rejections).
    const double mass = integrateHemisphere([&](const glm::vec3& wi) { return bsdf.pdf(wo, wi); });
    EXPECT_LE(mass, 1.0 + 5e-3);
    EXPECT_NEAR(mass, sampledMass / 4096.0, 0.03);
}

}  // namespace
}  // namespace gabortrace
