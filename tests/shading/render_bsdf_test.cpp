// The glTF BSDF against numerical integration: densities integrate to one, sampling
// matches the density, reciprocity, and white materials conserve energy (a BSDF-level
// white furnace).
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "bsdf_sample_spread.h"
#include "hemisphere_quadrature.h"
#include "sampling/sampler.h"
#include "sampling/sampling.h"
#include "shading/bsdf.h"

namespace gabortrace {
namespace {

using test::direction;
using test::integrateHemisphere;

TEST(RenderBsdf, PdfIntegratesToTheValidSampleFraction) {
    // Reflected visible normals can point below the horizon; those samples are rejected, so
    // the density over the hemisphere integrates to the fraction of valid samples (1 for
    // the cosine lobe, less for rough specular at grazing angles).
    for (float rough : {0.3f, 0.6f, 1.0f}) {
        for (float metallic : {0.0f, 1.0f}) {
            const GltfBsdf bsdf(glm::vec3(0.8f, 0.5f, 0.2f), metallic, rough);
            for (float cosO : {0.9f, 0.5f, 0.15f}) {
                const glm::vec3 wo = direction(cosO, 0.3f);
                const double total =
                    integrateHemisphere([&](const glm::vec3& wi) { return bsdf.pdf(wo, wi); });
                const double valid = test::validSampleFraction(
                    [&](PixelSampler& rng) {
                        const float ul = rng.next1D();
                        return bsdf.sample(wo, ul, rng.next2D());
                    },
                    1 << 16);
                EXPECT_NEAR(total, valid, 0.01)
                    << "roughness " << rough << " metallic " << metallic << " cos " << cosO;
                EXPECT_LE(total, 1.005);
            }
        }
    }
}

TEST(RenderBsdf, WhiteMaterialsConserveEnergy) {
    for (float rough : {0.1f, 0.3f, 0.5f, 0.8f, 1.0f}) {
        for (float metallic : {0.0f, 1.0f}) {
            const GltfBsdf bsdf(glm::vec3(1.0f), metallic, rough);
            for (float cosO : {1.0f, 0.7f, 0.3f, 0.1f}) {
                const glm::vec3 wo = direction(cosO, 0.0f);
                // Monte Carlo with the BSDF's own sampling: the mean weight is the albedo.
                double mean = 0.0;
                const int n = 1 << 16;
                for (int s = 0; s < n; ++s) {
                    PixelSampler rng(17, 3, static_cast<std::uint32_t>(s), 99);
                    const float ul = rng.next1D();
                    const BsdfSample bs = bsdf.sample(wo, ul, rng.next2D());
                    if (bs.valid) mean += bs.weight.g;
                }
                mean /= n;
                EXPECT_NEAR(mean, 1.0, 0.01)
                    << "metallic " << metallic << " roughness " << rough << " cos " << cosO;
            }
        }
    }
}

TEST(RenderBsdf, SampledWeightsMatchEvalOverPdf) {
    const GltfBsdf bsdf(glm::vec3(0.7f, 0.4f, 0.9f), 0.4f, 0.45f);
    const glm::vec3 wo = direction(0.6f, 1.0f);
    for (std::uint32_t s = 0; s < 256; ++s) {
        PixelSampler rng(1, 2, s, 5);
        const float ul = rng.next1D();
        const BsdfSample bs = bsdf.sample(wo, ul, rng.next2D());
        if (!bs.valid) continue;
        EXPECT_NEAR(bs.pdf, bsdf.pdf(wo, bs.wi), 1e-4f * bs.pdf);
        const glm::vec3 expected = bsdf.eval(wo, bs.wi) * bs.wi.z / bs.pdf;
        EXPECT_NEAR(bs.weight.r, expected.r, 1e-4f * (1.0f + expected.r));
    }
}

TEST(RenderBsdf, LobeChoiceIsNearTheLeastVarianceMixture) {
    // The BSDF's own sampling against every fixed mixture q visible normals + (1 - q) cosine,
    // weighted by the same eval: its spread must be near the best of them. An energy-only
    // lobe choice fails at high roughness, where rough metal's f cos is close to a cosine and
    // visible normals lose samples below the horizon (10-20x the best spread at roughness 1).
    // Metals are tabulated for exactly this, so they must come within 15%; a layered
    // material's shares are per lobe, so its mixture is only near the best.
    struct Material {
        glm::vec3 color;
        float metallic, roughness;
        double slack;  // allowed excess spread: own <= (1 + slack) best + slack / 4
    };
    const Material materials[] = {{glm::vec3(0.8f, 0.0f, 0.0f), 1.0f, 1.0f, 0.15},
                                  {glm::vec3(0.9f), 1.0f, 0.8f, 0.15},
                                  {glm::vec3(0.9f, 0.6f, 0.3f), 1.0f, 0.5f, 0.15},
                                  {glm::vec3(0.9f), 1.0f, 0.2f, 0.15},
                                  {glm::vec3(0.8f, 0.0f, 0.0f), 0.4f, 1.0f, 0.3},
                                  {glm::vec3(0.0f, 0.8f, 0.8f), 0.4f, 0.2f, 0.3},
                                  {glm::vec3(0.34f, 0.68f, 1.0f), 0.0f, 0.5f, 0.3},
                                  {glm::vec3(0.34f, 0.68f, 1.0f), 0.0f, 1.0f, 0.3}};
    const int n = 1 << 14;
    for (const Material& mat : materials) {
        const GltfBsdf bsdf(mat.color, mat.metallic, mat.roughness);
        const float alpha = ggx::alphaFromRoughness(mat.roughness);
        for (float cosO : {0.9f, 0.5f, 0.25f}) {
            const glm::vec3 wo = direction(cosO, 0.7f);
            const double own =
                test::relativeSpread([&](glm::vec2 u) { return bsdf.sample(wo, u); }, n);
            double best = 1e30;
            for (int k = 0; k <= 10; ++k) {
                const float q = 0.1f * static_cast<float>(k);
                const double spread = test::relativeSpread(
                    [&](glm::vec2 u) { return test::sampleFixedMixture(bsdf, wo, alpha, q, u); },
                    n);
                best = std::min(best, spread);
            }
            EXPECT_LE(own, (1.0 + mat.slack) * best + mat.slack / 4.0)
                << "colour " << mat.color.r << " metallic " << mat.metallic << " roughness "
                << mat.roughness << " cos " << cosO;
        }
    }
}

TEST(RenderBsdf, SamplingFollowsThePdf) {
    // The fraction of samples landing in a cone around a direction equals the integral of
    // the pdf over that cone.
    const GltfBsdf bsdf(glm::vec3(0.9f), 0.5f, 0.35f);
    const glm::vec3 wo = direction(0.5f, 0.0f);
    const glm::vec3 mirror(-wo.x, -wo.y, wo.z);
    for (float coneCos : {0.99f, 0.95f, 0.8f}) {
        const auto inCone = [&](const glm::vec3& w) { return glm::dot(w, mirror) > coneCos; };
        const double expected = integrateHemisphere(
            [&](const glm::vec3& wi) { return inCone(wi) ? bsdf.pdf(wo, wi) : 0.0f; }, 2048, 1024);
        const int n = 1 << 17;
        int hits = 0;
        for (int s = 0; s < n; ++s) {
            PixelSampler rng(4, 4, static_cast<std::uint32_t>(s), 1);
            const float ul = rng.next1D();
            const BsdfSample bs = bsdf.sample(wo, ul, rng.next2D());
            if (bs.valid && inCone(bs.wi)) ++hits;
        }
        const double measured = static_cast<double>(hits) / n;
        const double sigma = std::sqrt(expected * (1.0 - expected) / n);
        EXPECT_NEAR(measured, expected, 5.0 * sigma + 1e-3) << "cone " << coneCos;
    }
}

TEST(RenderBsdf, Reciprocal) {
    const GltfBsdf bsdf(glm::vec3(0.3f, 0.6f, 0.9f), 0.3f, 0.6f);
    for (float a : {0.2f, 0.5f, 0.9f}) {
        for (float b : {0.3f, 0.7f}) {
            const glm::vec3 w1 = direction(a, 0.4f), w2 = direction(b, 2.5f);
            const glm::vec3 f12 = bsdf.eval(w1, w2), f21 = bsdf.eval(w2, w1);
            EXPECT_NEAR(f12.r, f21.r, 1e-5f * (1.0f + f12.r));
            EXPECT_NEAR(f12.b, f21.b, 1e-5f * (1.0f + f12.b));
        }
    }
}

TEST(RenderBsdf, TabulatedAlbedoMatchesQuadrature) {
    // Single-scattering GGX albedo by direct quadrature of D G2 F / (4 cos_o).
    for (float rough : {0.25f, 0.5f, 1.0f}) {
        const float alpha = ggx::alphaFromRoughness(rough);
        for (float cosO : {0.8f, 0.4f}) {
            const glm::vec3 wo = direction(cosO, 0.0f);
            const double e = integrateHemisphere([&](const glm::vec3& wi) {
                const glm::vec3 h = glm::normalize(wo + wi);
                const float g2 =
                    1.0f / (1.0f + ggx::lambda(wo.z, alpha) + ggx::lambda(wi.z, alpha));
                return ggx::ndf(h.z, alpha) * g2 / (4.0f * wo.z);
            });
            EXPECT_NEAR(ggx::directionalAlbedo(cosO, rough, 1.0f), e, 0.004)
                << "roughness " << rough << " cos " << cosO;
        }
    }
    // At roughness 1 single scattering loses energy: the compensation lobe has work to do.
    EXPECT_LT(ggx::averageAlbedo(1.0f, 1.0f), 0.9f);
    EXPECT_GT(ggx::averageAlbedo(0.05f, 1.0f), 0.99f);
}

}  // namespace
}  // namespace gabortrace
