// The layers of the glTF BSDF (KHR_materials_ior, _specular, _clearcoat) against numerical
// integration: the f0 the extensions define at normal incidence, white furnaces of a coat over
// white bases (energy at most 1, and what the base loses is the coat's Fresnel-weighted
// albedo), densities that integrate to one, reciprocity, and the coat's own lobe in the
// least-variance choice.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "bsdf_sample_spread.h"
#include "hemisphere_quadrature.h"
#include "sampling/sampler.h"
#include "sampling/sampling.h"
#include "shading/bsdf.h"
#include "shading/coat_compensation.h"

namespace gabortrace {
namespace {

using test::direction;
using test::integrateHemisphere;

// The mean of f cos / pdf over the BSDF's own samples: its directional albedo at wo.
glm::dvec3 sampledAlbedo(const GltfBsdf& bsdf, const glm::vec3& wo, int n = 1 << 16) {
    glm::dvec3 mean(0.0);
    for (int s = 0; s < n; ++s) {
        PixelSampler rng(17, 3, static_cast<std::uint32_t>(s), 99);
        const BsdfSample bs = bsdf.sample(wo, rng.next2D());
        if (bs.valid) mean += glm::dvec3(bs.weight);
    }
    return mean / static_cast<double>(n);
}

BsdfInputs coated(const glm::vec3& base, float metallic, float roughness, float coat,
                  float coatRoughness) {
    BsdfInputs in;
    in.baseColor = base;
    in.metallic = metallic;
    in.roughness = roughness;
    in.clearcoat = coat;
    in.clearcoatRoughness = coatRoughness;
    return in;
}

// The coat's albedo from its definition, c F(v.h) D G2 / (4 cos_o) integrated over the
// hemisphere with Schlick's Fresnel of f0 = 0.04, with no table involved: a 128 x 128 grid of
// visible normals (whose density makes the integrand F G2 / G1), which resolves narrow lobes at
// grazing angles where a quadrature over directions does not.
double coatAlbedoReference(const glm::vec3& wo, float coat, float coatRoughness) {
    const float alpha = ggx::alphaFromRoughness(coatRoughness);
    const int n = 128;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            const glm::vec2 u((i + 0.5f) / n, (j + 0.5f) / n);
            const glm::vec3 h = ggx::sampleVisibleNormal(wo, alpha, u);
            const float voh = glm::dot(wo, h);
            const glm::vec3 wi = 2.0f * voh * h - wo;
            if (wi.z <= 0.0f || voh <= 0.0f) continue;
            const float fresnel = 0.04f + 0.96f * std::pow(1.0f - voh, 5.0f);
            const float lo = ggx::lambda(wo.z, alpha);
            sum += fresnel * (1.0f + lo) / (1.0f + lo + ggx::lambda(wi.z, alpha));
        }
    }
    return coat * sum / (n * n);
}

TEST(LayeredBsdf, NormalIncidenceReflectanceIsTheExtensionsF0) {
    // KHR_materials_ior and _specular: a smooth dielectric over a black base reflects
    // ((ior - 1) / (ior + 1))^2 specularColor specular at normal incidence, per channel.
    const glm::vec3 wo(0.0f, 0.0f, 1.0f);
    for (float ior : {1.0f, 1.33f, 1.5f, 2.4f}) {
        for (const glm::vec3 color :
             {glm::vec3(1.0f), glm::vec3(1.0f, 0.5f, 0.1f), glm::vec3(4.0f, 2.0f, 0.5f)}) {
            for (float specular : {1.0f, 0.5f}) {
                const float r = (ior - 1.0f) / (ior + 1.0f);
                BsdfInputs in;
                in.baseColor = glm::vec3(0.0f);
                in.metallic = 0.0f;
                in.roughness = 0.0f;
                in.specularWeight = specular;
                in.specularF0 = glm::min(r * r * color, glm::vec3(1.0f));
                const glm::dvec3 albedo = sampledAlbedo(GltfBsdf(in), wo, 1 << 12);
                for (int k = 0; k < 3; ++k) {
                    const double want = std::min(r * r * color[k], 1.0f) * specular;
                    EXPECT_NEAR(albedo[k], want, 0.01 * want + 1e-5)
                        << "ior " << ior << " colour " << color[k] << " specular " << specular;
                }
            }
        }
    }
}

TEST(LayeredBsdf, SpecularWeightHandsTheEnergyToTheDiffuseBase) {
    // fresnel_mix: a white base under a weaker or tinted specular layer still reflects
    // everything (the base takes what the strongest channel leaves), never more.
    for (float specular : {0.0f, 0.5f, 1.0f}) {
        for (const glm::vec3 f0 : {glm::vec3(0.04f), glm::vec3(0.2f, 0.1f, 0.02f)}) {
            BsdfInputs in;
            in.baseColor = glm::vec3(1.0f);
            in.metallic = 0.0f;
            in.roughness = 0.4f;
            in.specularWeight = specular;
            in.specularF0 = f0;
            for (float cosO : {0.9f, 0.4f, 0.1f}) {
                const glm::dvec3 a = sampledAlbedo(GltfBsdf(in), direction(cosO, 0.2f));
                // The strongest channel conserves energy; the others lose what their weaker
                // Fresnel leaves unreflected.
                EXPECT_NEAR(a.r, 1.0, 0.01) << "specular " << specular << " cos " << cosO;
                EXPECT_LE(a.g, a.r + 1e-3);
                EXPECT_LE(a.b, a.r + 1e-3);
            }
        }
    }
}

TEST(LayeredBsdf, CoatAloneReflectsItsFresnelWeightedAlbedo) {
    // Over a black base, only the coat reflects: its albedo is c E_coat, by the definition's
    // quadrature; at normal incidence a smooth coat reflects c f0 = 0.04 c.
    for (float coat : {0.5f, 1.0f}) {
        for (float coatRoughness : {0.1f, 0.4f, 0.8f}) {
            BsdfInputs in = coated(glm::vec3(0.0f), 0.0f, 0.5f, coat, coatRoughness);
            in.specularWeight = 0.0f;
            const GltfBsdf bsdf(in);
            for (float cosO : {0.95f, 0.5f, 0.15f}) {
                const glm::vec3 wo = direction(cosO, 0.4f);
                const double want = coatAlbedoReference(wo, coat, coatRoughness);
                EXPECT_NEAR(sampledAlbedo(bsdf, wo).g, want, 0.003 + 0.02 * want)
                    << "coat " << coat << " roughness " << coatRoughness << " cos " << cosO;
            }
        }
    }
    BsdfInputs in = coated(glm::vec3(0.0f), 0.0f, 0.5f, 1.0f, 0.0f);
    in.specularWeight = 0.0f;
    EXPECT_NEAR(sampledAlbedo(GltfBsdf(in), glm::vec3(0, 0, 1), 1 << 12).g, 0.04, 4e-4);
}

TEST(LayeredBsdf, CoatLossTableMatchesItsIntegral) {
    // The compensation's table (256 samples an entry, trilinear) against 16 times the samples,
    // off its nodes; the losses are a few percent, the table within 0.002 of them.
    for (float base : {0.2f, 0.55f, 0.95f}) {
        for (float coatRoughness : {0.05f, 0.4f}) {
            for (float mu : {0.9f, 0.5f, 0.2f}) {
                const double want = coat::integrateMetalLoss(mu, base, coatRoughness, 1 << 12);
                EXPECT_NEAR(coat::metalLoss(mu, base, coatRoughness), want, 0.002 + 0.05 * want)
                    << "base " << base << " coat roughness " << coatRoughness << " mu " << mu;
            }
        }
    }
    EXPECT_GT(coat::metalLossAverage(1.0f, 0.1f), 0.01f);  // what the furnace lost before
}

TEST(LayeredBsdf, CoatOverWhiteBasesWhiteFurnace) {
    // A coat over a white diffuse base (ideally 1: what the coat does not reflect reaches the
    // base and comes back) and over white metal: at most 1, and the base loses no more than
    // the coat reflects (total >= coat albedo + (1 - coat albedo) x base albedo - slack).
    struct Base {
        float metallic, roughness;
        double slack;  // allowed shortfall below the ideal layering
    };
    // The specular lobes' reciprocal attenuation, 1 - max(E_coat(wo), E_coat(wi)), is exact for
    // a narrow lobe and takes more the wider the base's lobe spreads over coat albedos unlike
    // its own; over metal a compensation lobe returns that (coat_compensation.h). Before it the
    // shortfall under metal was 2.2% at roughness 0.1, 3.8% at 0.5 and 4.1% at 1 (the furnace
    // 0.958 to 0.962 at roughness 1); now the diffuse base (its dielectric layer) loses at most
    // 0.8% and metal at most 1% (the worst of coats 0.5 and 1, roughness 0.05 to 0.7, cos 1 to
    // 0.1); the highest total is 1.002.
    for (const Base base :
         {Base{0.0f, 0.5f, 0.012}, Base{0.0f, 1.0f, 0.012}, Base{1.0f, 0.1f, 0.012},
          Base{1.0f, 0.5f, 0.012}, Base{1.0f, 1.0f, 0.012}}) {
        for (float coat : {0.5f, 1.0f}) {
            for (float coatRoughness : {0.05f, 0.3f, 0.7f}) {
                const GltfBsdf bare(
                    coated(glm::vec3(1.0f), base.metallic, base.roughness, 0.0f, 0.0f));
                const GltfBsdf bsdf(
                    coated(glm::vec3(1.0f), base.metallic, base.roughness, coat, coatRoughness));
                for (float cosO : {1.0f, 0.7f, 0.3f, 0.1f}) {
                    const glm::vec3 wo = direction(cosO, 0.0f);
                    const double total = sampledAlbedo(bsdf, wo, 1 << 14).g;
                    const double below = sampledAlbedo(bare, wo, 1 << 14).g;
                    const double ec = coatAlbedoReference(wo, coat, coatRoughness);
                    const double ideal = ec + (1.0 - ec) * below;
                    EXPECT_LE(total, 1.005) << "metallic " << base.metallic << " roughness "
                                            << base.roughness << " coat " << coat << " coat "
                                            << "roughness " << coatRoughness << " cos " << cosO;
                    EXPECT_GE(total, ideal - base.slack)
                        << "metallic " << base.metallic << " roughness " << base.roughness
                        << " coat " << coat << " coat roughness " << coatRoughness << " cos "
                        << cosO << " (ideal " << ideal << ")";
                }
            }
        }
    }
}

// The layered combinations the tests below try: coloured f0, weaker specular, coats of
// several roughnesses over diffuse, metal and a mix, and a coat with its own normal.
std::vector<BsdfInputs> layeredMaterials(bool withTiltedCoat) {
    std::vector<BsdfInputs> out;
    BsdfInputs a = coated(glm::vec3(0.8f, 0.5f, 0.2f), 0.0f, 0.5f, 0.0f, 0.0f);
    a.specularF0 = glm::vec3(0.3f, 0.1f, 0.05f);
    a.specularWeight = 0.7f;
    out.push_back(a);
    out.push_back(coated(glm::vec3(0.8f, 0.5f, 0.2f), 0.0f, 0.6f, 1.0f, 0.3f));
    out.push_back(coated(glm::vec3(0.9f, 0.6f, 0.3f), 1.0f, 0.4f, 0.7f, 0.6f));
    BsdfInputs d = coated(glm::vec3(0.3f, 0.6f, 0.9f), 0.4f, 1.0f, 1.0f, 0.35f);
    d.specularF0 = glm::vec3(0.08f);
    out.push_back(d);
    if (withTiltedCoat) {
        BsdfInputs t = coated(glm::vec3(0.7f), 0.0f, 0.5f, 1.0f, 0.3f);
        t.clearcoatNormal = glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f));
        out.push_back(t);
    }
    return out;
}

TEST(LayeredBsdf, PdfIntegratesToTheValidSampleFraction) {
    // As RenderBsdf's: reflected visible normals below the horizon are rejected samples, so
    // the density integrates to the fraction of valid ones (1 for a smooth lobe).
    for (const BsdfInputs& in : layeredMaterials(/*withTiltedCoat=*/true)) {
        const GltfBsdf bsdf(in);
        for (float cosO : {0.9f, 0.5f, 0.15f}) {
            const glm::vec3 wo = direction(cosO, 0.3f);
            const double total =
                integrateHemisphere([&](const glm::vec3& wi) { return bsdf.pdf(wo, wi); });
            const double valid = test::validSampleFraction(
                [&](PixelSampler& rng) { return bsdf.sample(wo, rng.next2D()); }, 1 << 16);
            EXPECT_NEAR(total, valid, 0.01)
                << "coat " << in.clearcoat << " metallic " << in.metallic << " cos " << cosO;
            EXPECT_LE(total, 1.005);
        }
    }
}

TEST(LayeredBsdf, SampledWeightsMatchEvalOverPdf) {
    for (const BsdfInputs& in : layeredMaterials(/*withTiltedCoat=*/true)) {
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
            EXPECT_NEAR(bs.weight.r, expected.r, 1e-4f * (1.0f + expected.r));
        }
        EXPECT_GT(valid, 400);
    }
}

TEST(LayeredBsdf, ReciprocalOverTheHemisphere) {
    // f(wo, wi) = f(wi, wo) on a grid of direction pairs over the hemisphere, for every layered
    // combination whose layers share one normal.
    for (const BsdfInputs& in : layeredMaterials(/*withTiltedCoat=*/false)) {
        const GltfBsdf bsdf(in);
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
        EXPECT_LT(worst, 1e-5) << "coat " << in.clearcoat << " metallic " << in.metallic;
    }
}

TEST(LayeredBsdf, SmoothCoatIsSampledByItsOwnLobe) {
    // A smooth coat over a rough diffuse base: its sharp highlight must come from the coat's
    // visible normals. Without that lobe (the base's rough visible normals and the cosine lobe
    // only) the weight's spread is over 10 times larger.
    const GltfBsdf bsdf(coated(glm::vec3(0.5f), 0.0f, 0.9f, 1.0f, 0.05f));
    const float alpha = ggx::alphaFromRoughness(0.9f);
    const glm::vec3 wo = direction(0.7f, 0.0f);
    const auto spread = [](auto&& sample) { return test::relativeSpread(sample, 1 << 14); };
    const double own = spread([&](glm::vec2 u) { return bsdf.sample(wo, u); });
    const double withoutCoatLobe =
        spread([&](glm::vec2 u) { return test::sampleFixedMixture(bsdf, wo, alpha, 0.5f, u); });
    EXPECT_LT(own * 10.0, withoutCoatLobe) << "own " << own << ", without " << withoutCoatLobe;
    EXPECT_LT(own, 1.0);
}

}  // namespace
}  // namespace gabortrace
