// KHR_materials_anisotropy's GGX in the glTF BSDF: strength 0 is the isotropic lobe bit for
// bit, the lobe widens along its direction only, its albedo table matches a finer integration,
// white furnaces stay at 1 (at least 0.97), densities integrate to the valid-sample fraction,
// sampled weights equal eval / pdf, and it is reciprocal.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "bsdf_sample_spread.h"
#include "hemisphere_quadrature.h"
#include "sampling/sampler.h"
#include "sampling/sampling.h"
#include "shading/anisotropic_albedo.h"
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

TEST(AnisotropyBsdf, AlbedoTableMatchesAFinerIntegration) {
    // Between the table's nodes (bilinear in each of its four axes) against 48 x 48 strata at
    // the point itself; and for alpha_t = alpha_b, the isotropic table.
    struct Point {
        float mu, phi, alphaT, alphaB;
    };
    for (const Point& p : {Point{0.93f, 0.2f, 0.6f, 0.05f}, Point{0.5f, 1.1f, 0.9f, 0.3f},
                           Point{0.2f, 1.45f, 1.0f, 0.04f}, Point{0.07f, 0.7f, 0.35f, 0.2f},
                           Point{0.35f, 2.6f, 0.75f, 0.5f}}) {
        const ggx::AlbedoTerms table = ggx::anisotropicAlbedoTerms(p.mu, p.phi, p.alphaT, p.alphaB);
        const ggx::AlbedoTerms fine =
            ggx::integrateAnisotropicAlbedo(p.mu, p.phi, p.alphaT, p.alphaB, 48);
        EXPECT_NEAR(table.a, fine.a, 0.01 + 0.02 * fine.a) << p.mu << " " << p.phi;
        EXPECT_NEAR(table.b, fine.b, 0.01 + 0.02 * fine.b) << p.mu << " " << p.phi;
    }
    for (float roughness : {0.3f, 0.6f, 0.9f})
        for (float mu : {0.15f, 0.5f, 0.9f}) {
            const float alpha = ggx::alphaFromRoughness(roughness);
            EXPECT_NEAR(ggx::anisotropicAlbedoTerms(mu, 0.4f, alpha, alpha).at(1.0f),
                        ggx::directionalAlbedo(mu, roughness, 1.0f), 0.01)
                << roughness << " " << mu;
        }
}

TEST(AnisotropyBsdf, WhiteFurnaceAtMostOne) {
    // The albedo scaling, the compensation lobe and their means use the anisotropic lobe's own
    // albedo (anisotropic_albedo.h), by azimuth. With the isotropic roughness's tables white
    // metal at strength 0.9, roughness 0.5 kept only 0.667 at normal incidence. The table's
    // interpolation leaves about 1% either way (measured 0.979 to 1.0099 here).
    double lowest = 2.0, highest = 0.0;
    for (float metallic : {0.0f, 1.0f}) {
        for (float roughness : {0.2f, 0.5f, 0.8f}) {
            for (float strength : {0.5f, 0.9f, 1.0f}) {
                const GltfBsdf bsdf(brushed(metallic, roughness, strength, 0.3f));
                for (float cosO : {1.0f, 0.6f, 0.3f, 0.1f}) {
                    for (float phi : {0.0f, 0.8f, 1.9f}) {
                        const double a = anisotropicAlbedo(bsdf, direction(cosO, phi));
                        lowest = std::min(lowest, a);
                        highest = std::max(highest, a);
                        EXPECT_LE(a, 1.012)
                            << "metallic " << metallic << " roughness " << roughness << " strength "
                            << strength << " cos " << cosO << " phi " << phi;
                        EXPECT_GE(a, 0.97)
                            << "metallic " << metallic << " roughness " << roughness << " strength "
                            << strength << " cos " << cosO << " phi " << phi;
                    }
                }
            }
        }
    }
    std::printf("white furnace from %.4f to %.4f\n", lowest, highest);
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
