// KHR_materials_transmission's glass lobe (bsdf_transmission.h) inside the glTF BSDF, against
// numerical integration over the whole sphere: Fresnel at normal incidence, energy of smooth
// and rough glass seen from either side (refraction's 1 / eta^2 of radiance undone), the thin
// sheet's white furnace, densities that integrate to the valid-sample fraction, sampled weights
// equal to eval / pdf, reciprocity (generalised by eta^2 for refraction), and the mixes with the
// opaque dielectric and a coat.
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

glm::vec3 mirrorZ(const glm::vec3& w) {
    return {w.x, w.y, -w.z};
}

BsdfInputs glassInputs(float roughness, float eta, bool thin, float transmission = 1.0f) {
    BsdfInputs in;
    in.baseColor = glm::vec3(1.0f);
    in.metallic = 0.0f;
    in.roughness = roughness;
    in.transmission = transmission;
    in.thinWalled = thin;
    in.eta = eta;
    const float r = (std::max(eta, 1.0f / eta) - 1.0f) / (std::max(eta, 1.0f / eta) + 1.0f);
    in.specularF0 = glm::vec3(r * r);
    return in;
}

struct GlassAlbedo {
    double reflected = 0.0, transmitted = 0.0;  // transmitted: energy, times eta^2
    double total() const { return reflected + transmitted; }
};

// The mean of f |cos| / pdf over the BSDF's own samples, split by side; refraction's radiance
// factor 1 / eta^2 is undone, so the sum is the energy the surface keeps.
GlassAlbedo glassAlbedo(const GltfBsdf& bsdf, const glm::vec3& wo, float eta, int n = 1 << 16) {
    GlassAlbedo a;
    for (int s = 0; s < n; ++s) {
        PixelSampler rng(23, 4, static_cast<std::uint32_t>(s), 71);
        const BsdfSample bs = bsdf.sample(wo, rng.next2D());
        if (!bs.valid) continue;
        if (bs.wi.z > 0.0f)
            a.reflected += bs.weight.g;
        else
            a.transmitted += bs.weight.g * eta * eta;
    }
    a.reflected /= n;
    a.transmitted /= n;
    return a;
}

template <typename G>
double integrateSphere(G&& g) {
    return integrateHemisphere(g) +
           integrateHemisphere([&](const glm::vec3& w) { return g(mirrorZ(w)); });
}

TEST(TransmissionBsdf, SmoothGlassReflectsFresnelAndTransmitsTheRest) {
    // A smooth interface reflects the exact Fresnel reflectance, ((eta - 1) / (eta + 1))^2 at
    // normal incidence, and transmits all the rest: from outside (eta 1.5) and from inside
    // (1 / 1.5, total internal reflection beyond 41.8 degrees).
    for (float eta : {1.5f, 1.0f / 1.5f, 1.33f}) {
        const GltfBsdf bsdf(glassInputs(0.0f, eta, /*thin=*/false));
        for (float cosO : {1.0f, 0.8f, 0.5f, 0.2f}) {
            const glm::vec3 wo = direction(cosO, 0.3f);
            const GlassAlbedo a = glassAlbedo(bsdf, wo, eta, 1 << 14);
            const double want = dielectricFresnel(cosO, eta);
            EXPECT_NEAR(a.reflected, want, 0.002 + 0.01 * want) << "eta " << eta << " cos " << cosO;
            EXPECT_NEAR(a.total(), 1.0, 0.003) << "eta " << eta << " cos " << cosO;
        }
    }
    EXPECT_NEAR(dielectricFresnel(1.0f, 1.5f), 0.04f, 1e-6f);
    EXPECT_EQ(dielectricFresnel(0.5f, 1.0f / 1.5f), 1.0f);  // beyond the critical angle
}

TEST(TransmissionBsdf, RoughGlassLosesOnlyWhatSingleScatteringLoses) {
    // Rough glass (single scattering, no compensation lobe): energy at most 1 from either side,
    // and the loss bounded by what was measured (minima over the cosines below): 0.99 or more
    // at roughness 0.1 from both sides; at 0.3, 0.939 from outside and 0.883 from inside; at
    // 0.5, 0.912 and 0.797, the lowest at grazing. Inside, total internal reflection sends
    // light between microfacets, which single scattering drops.
    struct Case {
        float roughness;
        double outsideFloor, insideFloor;
    };
    for (const Case c : {Case{0.1f, 0.99, 0.99}, Case{0.3f, 0.93, 0.87}, Case{0.5f, 0.90, 0.78}}) {
        for (float eta : {1.5f, 1.0f / 1.5f}) {
            const GltfBsdf bsdf(glassInputs(c.roughness, eta, /*thin=*/false));
            for (float cosO : {1.0f, 0.7f, 0.4f, 0.15f}) {
                const GlassAlbedo a = glassAlbedo(bsdf, direction(cosO, 0.0f), eta, 1 << 15);
                EXPECT_LE(a.total(), 1.005)
                    << "r " << c.roughness << " eta " << eta << " cos " << cosO;
                EXPECT_GE(a.total(), eta > 1.0f ? c.outsideFloor : c.insideFloor)
                    << "r " << c.roughness << " eta " << eta << " cos " << cosO;
            }
        }
    }
}

TEST(TransmissionBsdf, ThinSheetWhiteFurnace) {
    // The thin sheet's reflection and its mirrored transmission share one white GGX lobe, and
    // the compensation lobe returns what single scattering loses: exactly 1 at any roughness.
    for (float roughness : {0.0f, 0.3f, 0.7f, 1.0f}) {
        const GltfBsdf bsdf(glassInputs(roughness, 1.5f, /*thin=*/true));
        for (float cosO : {1.0f, 0.6f, 0.3f, 0.1f}) {
            const GlassAlbedo a = glassAlbedo(bsdf, direction(cosO, 0.5f), 1.0f, 1 << 15);
            EXPECT_NEAR(a.total(), 1.0, 0.01) << "roughness " << roughness << " cos " << cosO;
            // Schlick's reflectance at cos 0.1 is 0.61 for f0 = 0.04.
            EXPECT_GT(a.transmitted, cosO > 0.2f ? 0.7 : 0.3)
                << "roughness " << roughness << " cos " << cosO;
        }
    }
}

// The combinations the density, weight and reciprocity tests try: the glass lobe alone (thin
// and refracting, from outside and inside, smooth and rough), mixed with the opaque dielectric,
// tinted, and under a coat.
std::vector<BsdfInputs> transmissiveMaterials() {
    std::vector<BsdfInputs> out;
    for (bool thin : {true, false}) {
        for (float roughness : {0.2f, 0.6f}) {
            out.push_back(glassInputs(roughness, 1.5f, thin));
            if (!thin) out.push_back(glassInputs(roughness, 1.0f / 1.5f, thin));
        }
    }
    BsdfInputs mix = glassInputs(0.4f, 1.5f, false, 0.5f);
    mix.baseColor = glm::vec3(0.9f, 0.6f, 0.3f);
    out.push_back(mix);
    BsdfInputs coatedThin = glassInputs(0.5f, 1.5f, true, 0.8f);
    coatedThin.clearcoat = 1.0f;
    coatedThin.clearcoatRoughness = 0.2f;
    out.push_back(coatedThin);
    return out;
}

TEST(TransmissionBsdf, PdfIntegratesToTheValidSampleFractionOverTheSphere) {
    for (const BsdfInputs& in : transmissiveMaterials()) {
        const GltfBsdf bsdf(in);
        // Not at grazing: the quadrature's nodes are concentrated at the poles and the narrow
        // transmitted lobe of a grazing wo lies near the horizon.
        for (float cosO : {0.9f, 0.5f, 0.25f}) {
            const glm::vec3 wo = direction(cosO, 0.3f);
            const double total =
                integrateSphere([&](const glm::vec3& wi) { return bsdf.pdf(wo, wi); });
            const double valid = test::validSampleFraction(
                [&](PixelSampler& rng) { return bsdf.sample(wo, rng.next2D()); }, 1 << 16);
            EXPECT_NEAR(total, valid, 0.01) << "thin " << in.thinWalled << " eta " << in.eta
                                            << " roughness " << in.roughness << " cos " << cosO;
            EXPECT_LE(total, 1.005);
        }
    }
}

TEST(TransmissionBsdf, SampledWeightsMatchEvalOverPdf) {
    for (const BsdfInputs& in : transmissiveMaterials()) {
        const GltfBsdf bsdf(in);
        // Within the critical angle seen from inside (cos 0.745 for 1 / 1.5).
        const glm::vec3 wo = direction(0.85f, 1.0f);
        int below = 0, valid = 0;
        for (std::uint32_t s = 0; s < 1024; ++s) {
            PixelSampler rng(1, 2, s, 5);
            const BsdfSample bs = bsdf.sample(wo, rng.next2D());
            if (!bs.valid) continue;
            ++valid;
            below += bs.wi.z < 0.0f;
            EXPECT_NEAR(bs.pdf, bsdf.pdf(wo, bs.wi), 1e-4f * bs.pdf);
            const glm::vec3 expected = bsdf.eval(wo, bs.wi) * std::abs(bs.wi.z) / bs.pdf;
            EXPECT_NEAR(bs.weight.g, expected.g, 1e-4f * (1.0f + expected.g));
        }
        EXPECT_GT(valid, 700);
        EXPECT_GT(below, 200) << "thin " << in.thinWalled << " eta " << in.eta;
    }
}

TEST(TransmissionBsdf, ReciprocalWithRefractionsEtaSquared) {
    // Reflection: f(wo, wi) = f(wi, wo). Transmission, seen from the other side (the same
    // interface with 1 / eta, directions mirrored into its frame): f_back(wi', wo') =
    // eta^2 f(wo, wi) (Veach's f(wo -> wi) / n_i^2 = f(wi -> wo) / n_o^2); 1 for the thin sheet.
    for (const BsdfInputs& in : transmissiveMaterials()) {
        if (in.clearcoat > 0.0f) continue;  // the coat sits on one side only
        BsdfInputs backIn = in;
        backIn.eta = 1.0f / in.eta;
        const GltfBsdf bsdf(in), back(backIn);
        const double factor = in.thinWalled ? 1.0 : in.eta * in.eta;
        double worst = 0.0;
        for (int i = 0; i < 12; ++i) {
            for (int j = 0; j < 12; ++j) {
                for (int k = 0; k < 8; ++k) {
                    const glm::vec3 w1 = direction((i + 0.5f) / 12.0f, 0.3f);
                    const glm::vec3 w2 = direction((j + 0.5f) / 12.0f, 0.3f + 0.785f * k);
                    const double r12 = bsdf.eval(w1, w2).g, r21 = bsdf.eval(w2, w1).g;
                    worst = std::max(worst, std::abs(r12 - r21) / (1.0 + r12));
                    const glm::vec3 below = mirrorZ(w2);
                    const double t = bsdf.eval(w1, below).g * factor;
                    const double tBack = back.eval(w2, mirrorZ(w1)).g;
                    worst = std::max(worst, std::abs(t - tBack) / (1.0 + t));
                }
            }
        }
        // Float rounding at the lobes' peaks; a wrong power of eta would be off by 100%.
        EXPECT_LT(worst, 2e-4) << "thin " << in.thinWalled << " eta " << in.eta << " roughness "
                               << in.roughness << " transmission " << in.transmission;
    }
}

TEST(TransmissionBsdf, MixedWithWhiteBasesAndCoatWhiteFurnace) {
    // Half glass, half white dielectric, with and without a coat, thin (exactly conserving) and
    // at roughness 0.3: at most 1 and at least 0.97. The coat's loss is the one of
    // LayeredBsdf.CoatOverWhiteBasesWhiteFurnace (its diffuse product form is exact).
    for (bool thin : {true, false}) {
        for (float coat : {0.0f, 1.0f}) {
            BsdfInputs in = glassInputs(0.3f, 1.5f, thin, 0.5f);
            in.clearcoat = coat;
            in.clearcoatRoughness = 0.2f;
            const GltfBsdf bsdf(in);
            for (float cosO : {1.0f, 0.6f, 0.3f}) {
                const GlassAlbedo a =
                    glassAlbedo(bsdf, direction(cosO, 0.0f), thin ? 1.0f : 1.5f, 1 << 15);
                EXPECT_LE(a.total(), 1.005)
                    << "thin " << thin << " coat " << coat << " cos " << cosO;
                EXPECT_GE(a.total(), 0.97)
                    << "thin " << thin << " coat " << coat << " cos " << cosO;
            }
        }
    }
}

TEST(TransmissionBsdf, TintColoursOnlyTheTransmittedLight) {
    BsdfInputs in = glassInputs(0.0f, 1.5f, /*thin=*/true);
    in.baseColor = glm::vec3(1.0f, 0.5f, 0.0f);
    const GltfBsdf bsdf(in);
    const glm::vec3 wo(0.0f, 0.0f, 1.0f);
    glm::dvec3 reflected(0.0), transmitted(0.0);
    const int n = 1 << 12;
    for (int s = 0; s < n; ++s) {
        PixelSampler rng(3, 1, static_cast<std::uint32_t>(s), 8);
        const BsdfSample bs = bsdf.sample(wo, rng.next2D());
        if (!bs.valid) continue;
        (bs.wi.z > 0.0f ? reflected : transmitted) += glm::dvec3(bs.weight) / double(n);
    }
    EXPECT_NEAR(reflected.b, 0.04, 0.002);  // white reflection
    EXPECT_NEAR(transmitted.r, 0.96, 0.005);
    EXPECT_NEAR(transmitted.g, 0.48, 0.005);
    EXPECT_EQ(transmitted.b, 0.0);
}

}  // namespace
}  // namespace gabortrace
