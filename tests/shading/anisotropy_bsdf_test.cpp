// KHR_materials_anisotropy's GGX in the glTF BSDF: strength 0 is the isotropic lobe bit for
// bit, the lobe widens along its direction only, white furnaces stay at most 1 (the tables are the
// isotropic roughness's), densities integrate to the valid-sample fraction, sampled weights equal
// eval / pdf, and it is reciprocal.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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

BsdfInputs brushed(float metallic, float roughness, float strength, float angle) {
    BsdfInputs in;
    in.baseColor = glm::vec3(1.0f);
    in.metallic = metallic;
    in.roughness = roughness;
    in.anisotropy = strength;
    in.anisotropyDirection = glm::vec2(std::cos(angle), std::sin(angle));
    return in;
}

double anisotropicAlbedo(const GltfBsdf& bsdf, const glm::vec3& wo, int n = 1 << 15) {
    double mean = 0.0;
    for (int s = 0; s < n; ++s) {
        PixelSampler rng(13, 2, static_cast<std::uint32_t>(s), 77);
        const BsdfSample bs = bsdf.sample(wo, rng.next2D());
        if (bs.valid) mean += bs.weight.g;
    }
    return mean / n;
}

TEST(AnisotropyBsdf, StrengthZeroIsTheIsotropicLobe) {
    const GltfBsdf iso(brushed(1.0f, 0.4f, 0.0f, 0.7f));
    BsdfInputs plain = brushed(1.0f, 0.4f, 0.0f, 0.0f);
    const GltfBsdf reference(plain);
    const glm::vec3 wo = direction(0.7f, 0.2f);
    for (int k = 0; k < 16; ++k) {
        const glm::vec3 wi = direction(0.1f + 0.05f * k, 0.4f * k);
        EXPECT_EQ(iso.eval(wo, wi), reference.eval(wo, wi));
        EXPECT_EQ(iso.pdf(wo, wi), reference.pdf(wo, wi));
    }
}

TEST(AnisotropyBsdf, TheLobeWidensAlongItsDirection) {
    // Seen from the normal, a white metal of roughness 0.3 brushed along x reflects more toward
    // directions tilted along x than along y, by the same angle; turned by 90 degrees, the
    // opposite. Isotropic, the two are equal.
    const glm::vec3 wo(0.0f, 0.0f, 1.0f);
    const glm::vec3 alongX = direction(0.9f, 0.0f), alongY = direction(0.9f, 0.5f * kPi);
    const GltfBsdf x(brushed(1.0f, 0.3f, 0.8f, 0.0f)), y(brushed(1.0f, 0.3f, 0.8f, 0.5f * kPi));
    EXPECT_GT(x.eval(wo, alongX).g, 3.0f * x.eval(wo, alongY).g);
    EXPECT_GT(y.eval(wo, alongY).g, 3.0f * y.eval(wo, alongX).g);
    EXPECT_NEAR(x.eval(wo, alongX).g, y.eval(wo, alongY).g, 1e-4f * x.eval(wo, alongX).g);
    const GltfBsdf iso(brushed(1.0f, 0.3f, 0.0f, 0.0f));
    EXPECT_NEAR(iso.eval(wo, alongX).g, iso.eval(wo, alongY).g, 1e-5f);
}

TEST(AnisotropyBsdf, WhiteFurnaceAtMostOne) {
    // The albedo scaling and the compensation lobe use the isotropic roughness's tables, while
    // the anisotropic lobe loses more (it is rougher along its direction, alpha_t 0.86 for
    // strength 0.9 at roughness 0.5): at most 1, but white metal at strength 0.9 keeps only
    // 0.667 at normal incidence (0.74 to 0.85 at the other angles below); at strength 0.5, and
    // for the dielectric, 0.9 or more.
    for (float metallic : {0.0f, 1.0f}) {
        for (float strength : {0.5f, 0.9f}) {
            const GltfBsdf bsdf(brushed(metallic, 0.5f, strength, 0.3f));
            for (float cosO : {1.0f, 0.6f, 0.3f}) {
                for (float phi : {0.0f, 1.2f}) {
                    const double a = anisotropicAlbedo(bsdf, direction(cosO, phi));
                    EXPECT_LE(a, 1.005) << "metallic " << metallic << " strength " << strength;
                    EXPECT_GE(a, metallic > 0.0f && strength > 0.6f ? 0.65 : 0.9)
                        << "metallic " << metallic << " strength " << strength << " cos " << cosO
                        << " phi " << phi;
                }
            }
        }
    }
}

std::vector<BsdfInputs> brushedMaterials() {
    std::vector<BsdfInputs> out = {brushed(1.0f, 0.2f, 0.9f, 0.4f),
                                   brushed(0.0f, 0.5f, 0.6f, 2.0f)};
    BsdfInputs coated = brushed(1.0f, 0.4f, 1.0f, -0.8f);
    coated.baseColor = glm::vec3(0.9f, 0.7f, 0.4f);
    coated.clearcoat = 0.7f;
    coated.clearcoatRoughness = 0.2f;
    out.push_back(coated);
    return out;
}

TEST(AnisotropyBsdf, PdfIntegratesToTheValidSampleFraction) {
    for (const BsdfInputs& in : brushedMaterials()) {
        const GltfBsdf bsdf(in);
        for (float cosO : {0.9f, 0.5f, 0.25f}) {
            const glm::vec3 wo = direction(cosO, 0.3f);
            const double total =
                integrateHemisphere([&](const glm::vec3& wi) { return bsdf.pdf(wo, wi); });
            const double valid = test::validSampleFraction(
                [&](PixelSampler& rng) { return bsdf.sample(wo, rng.next2D()); }, 1 << 16);
            EXPECT_NEAR(total, valid, 0.01) << "roughness " << in.roughness << " cos " << cosO;
        }
    }
}

TEST(AnisotropyBsdf, SampledWeightsMatchEvalOverPdfAndAreReciprocal) {
    for (const BsdfInputs& in : brushedMaterials()) {
        const GltfBsdf bsdf(in);
        const glm::vec3 wo = direction(0.6f, 1.0f);
        int valid = 0;
        for (std::uint32_t s = 0; s < 512; ++s) {
            PixelSampler rng(1, 2, s, 5);
            const BsdfSample bs = bsdf.sample(wo, rng.next2D());
            if (!bs.valid) continue;
            ++valid;
            EXPECT_NEAR(bs.pdf, bsdf.pdf(wo, bs.wi), 1e-4f * bs.pdf);
            const glm::vec3 expected = bsdf.eval(wo, bs.wi) * bs.wi.z / bs.pdf;
            EXPECT_NEAR(bs.weight.g, expected.g, 1e-4f * (1.0f + expected.g));
        }
        EXPECT_GT(valid, 350);
        double worst = 0.0;
        for (int i = 0; i < 12; ++i) {
            for (int j = 0; j < 12; ++j) {
                for (int k = 0; k < 8; ++k) {
                    const glm::vec3 w1 = direction((i + 0.5f) / 12.0f, 0.3f);
                    const glm::vec3 w2 = direction((j + 0.5f) / 12.0f, 0.3f + 0.785f * k);
                    const double f12 = bsdf.eval(w1, w2).g, f21 = bsdf.eval(w2, w1).g;
                    worst = std::max(worst, std::abs(f12 - f21) / (1.0 + f12));
                }
            }
        }
        EXPECT_LT(worst, 1e-5);
    }
}

}  // namespace
}  // namespace gabortrace
