// KHR_materials_sheen's Charlie lobe (bsdf_sheen.h) and its albedo scaling inside the glTF BSDF:
// the distribution's normalisation, the albedo table against the quadrature it comes from, a white
// sheen over a black base reflecting exactly its albedo, white furnaces over white bases (at most
// 1; the specification's albedo scaling is not exact), densities, sampled weights and
// reciprocity.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "bsdf_sample_spread.h"
#include "hemisphere_quadrature.h"
#include "sampling/sampler.h"
#include "sampling/sampling.h"
#include "shading/bsdf.h"
#include "shading/bsdf_sheen.h"

namespace gabortrace {
namespace {

using test::direction;
using test::integrateHemisphere;

BsdfInputs sheenOver(const glm::vec3& base, float metallic, glm::vec3 sheenColor,
                     float sheenRoughness) {
    BsdfInputs in;
    in.baseColor = base;
    in.metallic = metallic;
    in.roughness = 0.5f;
    in.sheenColor = sheenColor;
    in.sheenRoughness = sheenRoughness;
    return in;
}

glm::dvec3 sheenSampledAlbedo(const GltfBsdf& bsdf, const glm::vec3& wo, int n = 1 << 15) {
    glm::dvec3 mean(0.0);
    for (int s = 0; s < n; ++s) {
        PixelSampler rng(31, 6, static_cast<std::uint32_t>(s), 4);
        const BsdfSample bs = bsdf.sample(wo, rng.next2D());
        if (bs.valid) mean += glm::dvec3(bs.weight);
    }
    return mean / static_cast<double>(n);
}

TEST(SheenBsdf, CharlieDistributionIsNormalised) {
    // The integral of D(h) cos(theta_h) over the hemisphere of half vectors is 1.
    for (float roughness : {0.1f, 0.3f, 0.6f, 1.0f}) {
        const float alpha = sheen::alphaFromRoughness(roughness);
        const double total = integrateHemisphere(
            [&](const glm::vec3& h) { return sheen::charlieNdf(h.z, alpha) * h.z; });
        EXPECT_NEAR(total, 1.0, 2e-3) << "roughness " << roughness;
    }
}

TEST(SheenBsdf, AlbedoTableMatchesAFinerQuadrature) {
    for (float roughness : {0.1f, 0.35f, 0.7f, 1.0f}) {
        for (float mu : {0.05f, 0.3f, 0.6f, 0.95f}) {
            const double fine = sheen::integrateAlbedo(mu, roughness, 512, 256);
            EXPECT_NEAR(sheen::directionalAlbedo(mu, roughness), fine, 0.01 + 0.03 * fine)
                << "roughness " << roughness << " mu " << mu;
            EXPECT_GT(fine, 0.0);
        }
    }
}

TEST(SheenBsdf, SheenOverBlackReflectsItsAlbedo) {
    // Over a black base (no specular layer either), only the sheen reflects: its albedo E_sheen
    // times the colour, per channel, through the BSDF's own sampling.
    for (float roughness : {0.3f, 0.8f}) {
        BsdfInputs in = sheenOver(glm::vec3(0.0f), 0.0f, glm::vec3(1.0f, 0.5f, 0.25f), roughness);
        in.specularWeight = 0.0f;
        const GltfBsdf bsdf(in);
        for (float cosO : {0.9f, 0.5f, 0.2f}) {
            const glm::dvec3 a = sheenSampledAlbedo(bsdf, direction(cosO, 0.7f));
            const double want = sheen::integrateAlbedo(cosO, roughness, 256, 128);
            EXPECT_NEAR(a.r, want, 0.01 + 0.03 * want)
                << "roughness " << roughness << " cos " << cosO;
            EXPECT_NEAR(a.g, 0.5 * want, 0.01 + 0.03 * want);
            EXPECT_NEAR(a.b, 0.25 * want, 0.01 + 0.03 * want);
        }
    }
}

TEST(SheenBsdf, WhiteSheenOverWhiteBasesWhiteFurnace) {
    // Sheen over white diffuse and white metal: never above 1. The specification's scaling by
    // min(1 - E(wo), 1 - E(wi)) takes from the base more than the sheen gives back where the
    // sheen's albedo differs between the two directions, most at normal incidence: measured
    // minima 0.870 over diffuse (sheen roughness 0.7 and 1, cos 1; 0.933 at 0.3) and 0.927 over
    // metal (roughness 0.5), the rest between 0.95 and 0.997.
    for (float metallic : {0.0f, 1.0f}) {
        for (float roughness : {0.3f, 0.7f, 1.0f}) {
            const GltfBsdf bsdf(sheenOver(glm::vec3(1.0f), metallic, glm::vec3(1.0f), roughness));
            for (float cosO : {1.0f, 0.6f, 0.3f, 0.1f}) {
                const double a = sheenSampledAlbedo(bsdf, direction(cosO, 0.0f)).g;
                EXPECT_LE(a, 1.005)
                    << "metallic " << metallic << " roughness " << roughness << " cos " << cosO;
                EXPECT_GE(a, metallic > 0.0f ? 0.92 : 0.86)
                    << "metallic " << metallic << " roughness " << roughness << " cos " << cosO;
            }
        }
    }
}

std::vector<BsdfInputs> sheenMaterials() {
    std::vector<BsdfInputs> out;
    out.push_back(sheenOver(glm::vec3(0.8f, 0.2f, 0.2f), 0.0f, glm::vec3(0.9f, 0.9f, 1.0f), 0.4f));
    out.push_back(sheenOver(glm::vec3(0.6f), 1.0f, glm::vec3(0.3f, 0.8f, 0.5f), 0.9f));
    BsdfInputs coated = sheenOver(glm::vec3(0.2f, 0.3f, 0.7f), 0.0f, glm::vec3(1.0f), 0.2f);
    coated.clearcoat = 1.0f;
    coated.clearcoatRoughness = 0.3f;
    out.push_back(coated);
    return out;
}

TEST(SheenBsdf, PdfIntegratesToTheValidSampleFraction) {
    for (const BsdfInputs& in : sheenMaterials()) {
        const GltfBsdf bsdf(in);
        for (float cosO : {0.9f, 0.5f, 0.2f}) {
            const glm::vec3 wo = direction(cosO, 0.3f);
            const double total =
                integrateHemisphere([&](const glm::vec3& wi) { return bsdf.pdf(wo, wi); });
            const double valid = test::validSampleFraction(
                [&](PixelSampler& rng) { return bsdf.sample(wo, rng.next2D()); }, 1 << 16);
            EXPECT_NEAR(total, valid, 0.01) << "cos " << cosO;
        }
    }
}

TEST(SheenBsdf, SampledWeightsMatchEvalOverPdfAndAreReciprocal) {
    for (const BsdfInputs& in : sheenMaterials()) {
        const GltfBsdf bsdf(in);
        const glm::vec3 wo = direction(0.6f, 1.0f);
        for (std::uint32_t s = 0; s < 512; ++s) {
            PixelSampler rng(1, 2, s, 5);
            const BsdfSample bs = bsdf.sample(wo, rng.next2D());
            if (!bs.valid) continue;
            const glm::vec3 expected = bsdf.eval(wo, bs.wi) * bs.wi.z / bs.pdf;
            EXPECT_NEAR(bs.weight.g, expected.g, 1e-4f * (1.0f + expected.g));
        }
        double worst = 0.0;
        for (int i = 0; i < 12; ++i) {
            for (int j = 0; j < 12; ++j) {
                for (int k = 0; k < 8; ++k) {
                    const glm::vec3 w1 = direction((i + 0.5f) / 12.0f, 0.3f);
                    const glm::vec3 w2 = direction((j + 0.5f) / 12.0f, 0.3f + 0.785f * k);
                    const glm::vec3 f12 = bsdf.eval(w1, w2), f21 = bsdf.eval(w2, w1);
                    for (int c = 0; c < 3; ++c)
                        worst = std::max(
                            worst, std::abs(static_cast<double>(f12[c] - f21[c])) / (1.0 + f12[c]));
                }
            }
        }
        EXPECT_LT(worst, 1e-5);
    }
}

}  // namespace
}  // namespace gabortrace
