// KHR_materials_iridescence's thin-film Fresnel (thin_film.h) against a brute-force spectral
// computation written independently of it: the Airy reflectance of the two-interface film summed
// to all orders in closed form (complex amplitudes), integrated over 360-830 nm against an
// analytic fit of the CIE 1931 colour matching functions (Wyman, Sloan and Shirley 2013, not the
// reference's Gaussian fit in wavenumber); the film in the glTF BSDF: factor and thickness 0 leave
// the base's Fresnel exactly, and white furnaces stay at most 1.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include <glm/geometric.hpp>

#include "bsdf_sample_spread.h"
#include "hemisphere_quadrature.h"
#include "sampling/sampler.h"
#include "shading/bsdf.h"
#include "shading/thin_film.h"

namespace gabortrace {
namespace {

using test::direction;
using test::integrateHemisphere;

// One lobe of the piecewise Gaussian fit: its width differs either side of its centre.
double lobe(double lambda, double centre, double below, double above) {
    const double t = (lambda - centre) / (lambda < centre ? below : above);
    return std::exp(-0.5 * t * t);
}

glm::dvec3 cie1931(double lambda) {
    return {1.056 * lobe(lambda, 599.8, 37.9, 31.0) + 0.362 * lobe(lambda, 442.0, 16.0, 26.7) -
                0.065 * lobe(lambda, 501.1, 20.4, 26.2),
            0.821 * lobe(lambda, 568.8, 46.9, 40.5) + 0.286 * lobe(lambda, 530.9, 16.3, 31.1),
            1.217 * lobe(lambda, 437.0, 11.8, 36.0) + 0.681 * lobe(lambda, 459.0, 26.0, 13.8)};
}

double schlick(double f0, double c) {
    return f0 + (1.0 - f0) * std::pow(1.0 - c, 5.0);
}

// The film's interfaces as the extension models them (Schlick reflectances, the base's index from
// its f0), as amplitudes with the physical signs: r = (n_from - n_to) / (n_from + n_to) < 0 going
// into a denser medium; r21 = -r12; the transmissions' product is 1 - R12.
struct Film {
    double r12, r23, t121, opd;
};

Film film(double cosTheta, double n2, double thickness, double f0) {
    const double n3 =
        (1.0 + std::sqrt(std::min(f0, 0.9999))) / (1.0 - std::sqrt(std::min(f0, 0.9999)));
    const double cos2 = std::sqrt(1.0 - (1.0 - cosTheta * cosTheta) / (n2 * n2));
    const double big12 = schlick(std::pow((n2 - 1.0) / (n2 + 1.0), 2.0), cosTheta);
    const double big23 = schlick(std::pow((n3 - n2) / (n3 + n2), 2.0), cos2);
    Film f;
    f.r12 = (n2 > 1.0 ? -1.0 : 1.0) * std::sqrt(big12);
    f.r23 = (n3 > n2 ? -1.0 : 1.0) * std::sqrt(big23);
    f.t121 = 1.0 - big12;
    f.opd = 2.0 * n2 * thickness * cos2;
    return f;
}

// Airy: every path bouncing k times inside the film, summed as a geometric series.
double airy(const Film& f, double delta) {
    const std::complex<double> e = std::polar(1.0, delta);
    const std::complex<double> r = f.r12 + f.t121 * f.r23 * e / (1.0 + f.r12 * f.r23 * e);
    return std::norm(r);
}

// Channel c of the film over a base of reflectance f0: the spectrum's XYZ (a flat 1 would be the
// fit's white, near (1, 1, 1)), split into its phase mean, kept as it is, and the rest, converted
// to Rec.709 (the extension's convention).
double bruteForce(double cosTheta, double n2, double thickness, double f0, int c) {
    const Film f = film(cosTheta, n2, thickness, f0);
    glm::dvec3 xyz(0.0), white(0.0);
    double yIntegral = 0.0;
    for (double lambda = 360.0; lambda <= 830.0; lambda += 0.25) {
        const glm::dvec3 cmf = cie1931(lambda);
        xyz += airy(f, 2.0 * M_PI * f.opd / lambda) * cmf;
        white += cmf;
        yIntegral += cmf.y;
    }
    xyz /= yIntegral;
    white /= yIntegral;
    double mean = 0.0;
    for (int k = 0; k < 4096; ++k)
        mean += airy(f, 2.0 * M_PI * (k + 0.5) / 4096.0) / 4096.0;
    const glm::vec3 rgb = thinfilm::xyzToRec709(glm::vec3(xyz - mean * white));
    return mean + rgb[c];
}

TEST(ThinFilm, MatchesABruteForceSpectralIntegration) {
    // Bases whose channels all lie on one side of the film's index (the reference gives X, Y and
    // Z the R, G and B channels' phases, exact when they agree): dielectrics of ior 1.5 under
    // films of 1.3 and 2.0, and a gold-like metal under 1.5, 120 to 1200 nm, cos 1 to 0.2. What
    // remains is the two fits of the curves (the reference's Gaussians in wavenumber, Wyman's
    // here): measured worst differences 0.011 (film 1.3), 0.018 (film 2.0) and 0.050 (the metal,
    // at cos 0.2 and 650-900 nm, of 0.63: its third and later harmonics are strong there, and
    // the reference's two alone were 0.098 off at 120 nm). Allowed 0.02 + 8% of the value.
    struct Case {
        float ior;
        glm::vec3 f0;
    };
    const Case cases[] = {
        {1.3f, glm::vec3(0.04f)}, {2.0f, glm::vec3(0.04f)}, {1.5f, glm::vec3(0.95f, 0.64f, 0.54f)}};
    for (const Case& k : cases) {
        double worst = 0.0;
        for (float thickness : {120.0f, 250.0f, 400.0f, 650.0f, 900.0f, 1200.0f}) {
            for (float cosTheta : {1.0f, 0.75f, 0.45f, 0.2f}) {
                const glm::vec3 got = thinfilm::fresnel(cosTheta, k.ior, thickness, k.f0);
                for (int c = 0; c < 3; ++c) {
                    const double want = bruteForce(cosTheta, k.ior, thickness, k.f0[c], c);
                    worst = std::max(worst, std::abs(got[c] - want));
                    EXPECT_NEAR(got[c], want, 0.02 + 0.08 * want)
                        << "ior " << k.ior << " f0 " << k.f0[c] << " thickness " << thickness
                        << " cos " << cosTheta << " channel " << c;
                }
            }
        }
        std::printf("film %.1f over f0 %.2f: worst |reference - brute force| %.4f\n", k.ior, k.f0.r,
                    worst);
    }
}

TEST(ThinFilm, ItsMeanIsThePhaseAverageOfTheAiryReflectance) {
    for (float ior : {1.2f, 1.6f, 2.4f}) {
        for (float f0 : {0.0f, 0.04f, 0.5f, 0.9f}) {
            for (float cosTheta : {1.0f, 0.5f, 0.1f}) {
                const Film f = film(cosTheta, ior, 300.0, f0);
                double mean = 0.0;
                for (int k = 0; k < 4096; ++k)
                    mean += airy(f, 2.0 * M_PI * (k + 0.5) / 4096.0) / 4096.0;
                EXPECT_NEAR(thinfilm::filmTerms(cosTheta, ior, 300.0f, glm::vec3(f0)).mean.g, mean,
                            1e-4 + 1e-4 * mean)
                    << "ior " << ior << " f0 " << f0 << " cos " << cosTheta;
            }
        }
    }
}

TEST(ThinFilm, ColoursVaryWithThicknessAndAngleAndStayInRange) {
    // A soap-like film over glass: at 300 nm and normal incidence the channels differ markedly,
    // and tilting changes them (the path difference shrinks with cos theta2).
    const glm::vec3 normal = thinfilm::fresnel(1.0f, 1.33f, 300.0f, glm::vec3(0.04f));
    const glm::vec3 tilted = thinfilm::fresnel(0.5f, 1.33f, 300.0f, glm::vec3(0.04f));
    // Measured: (0.021, 0.007, 0.027) magenta at normal incidence, (0.092, 0.075, 0.037) yellow
    // at cos 0.5.
    EXPECT_GT(std::max({normal.r, normal.g, normal.b}),
              2.0f * std::min({normal.r, normal.g, normal.b}));
    EXPECT_GT(glm::length(normal - tilted), 0.05f);
    for (float t = 0.0f; t <= 2000.0f; t += 37.0f)
        for (float c = 0.0f; c <= 1.0f; c += 0.05f)
            for (float f0 : {0.0f, 0.04f, 0.3f, 1.0f}) {
                const glm::vec3 f = thinfilm::fresnel(c, 1.8f, t, glm::vec3(f0));
                for (int k = 0; k < 3; ++k) {
                    EXPECT_GE(f[k], 0.0f);
                    EXPECT_LE(f[k], 1.0f);
                }
            }
    // A white metal stays a perfect mirror under any film.
    const glm::vec3 mirror = thinfilm::fresnel(0.6f, 1.5f, 350.0f, glm::vec3(1.0f));
    EXPECT_NEAR(mirror.r, 1.0f, 2e-3f);
    EXPECT_NEAR(mirror.b, 1.0f, 2e-3f);
}

TEST(ThinFilm, ThicknessZeroIsTheBaseFresnelAndFadesContinuously) {
    const glm::vec3 f0(0.9f, 0.5f, 0.04f);
    for (float c : {1.0f, 0.6f, 0.2f, 0.0f}) {
        const float m5 = std::pow(1.0f - c, 5.0f);
        EXPECT_EQ(thinfilm::fresnel(c, 1.6f, 0.0f, f0), f0 + (glm::vec3(1.0f) - f0) * m5);
        const glm::vec3 a = thinfilm::fresnel(c, 1.6f, 1e-3f, f0);
        EXPECT_LT(glm::length(a - thinfilm::fresnel(c, 1.6f, 0.0f, f0)), 1e-5f);
        const glm::vec3 below = thinfilm::fresnel(c, 1.6f, thinfilm::kFadeThickness - 1e-3f, f0);
        const glm::vec3 above = thinfilm::fresnel(c, 1.6f, thinfilm::kFadeThickness, f0);
        EXPECT_LT(glm::length(below - above), 1e-3f);
    }
}

BsdfInputs filmOn(glm::vec3 base, float metallic, float roughness, float weight, float ior,
                  float thickness) {
    BsdfInputs in;
    in.baseColor = base;
    in.metallic = metallic;
    in.roughness = roughness;
    in.iridescence = weight;
    in.iridescenceIor = ior;
    in.iridescenceThickness = thickness;
    return in;
}

TEST(IridescenceBsdf, FactorOrThicknessZeroIsTheBaseExactly) {
    for (float metallic : {0.0f, 0.4f, 1.0f}) {
        const BsdfInputs plain =
            filmOn(glm::vec3(0.7f, 0.4f, 0.2f), metallic, 0.35f, 0.0f, 1.3f, 0.0f);
        const GltfBsdf reference(plain);
        const GltfBsdf noWeight(filmOn(plain.baseColor, metallic, 0.35f, 0.0f, 1.8f, 400.0f));
        const GltfBsdf noThickness(filmOn(plain.baseColor, metallic, 0.35f, 1.0f, 1.8f, 0.0f));
        const glm::vec3 wo = direction(0.7f, 0.2f);
        for (int k = 0; k < 16; ++k) {
            const glm::vec3 wi = direction(0.05f + 0.06f * k, 0.4f * k);
            EXPECT_EQ(noWeight.eval(wo, wi), reference.eval(wo, wi));
            EXPECT_EQ(noThickness.eval(wo, wi), reference.eval(wo, wi));
            EXPECT_EQ(noWeight.pdf(wo, wi), reference.pdf(wo, wi));
            EXPECT_EQ(noThickness.pdf(wo, wi), reference.pdf(wo, wi));
        }
    }
}

TEST(IridescenceBsdf, AFilmColoursTheSpecularReflection) {
    // A smooth black dielectric under a 400 nm film of index 1.8: the mirror direction's
    // reflectance is the film's Fresnel, not 0.04 grey.
    const GltfBsdf bsdf(filmOn(glm::vec3(0.0f), 0.0f, 0.05f, 1.0f, 1.8f, 400.0f));
    const glm::vec3 wo = direction(0.8f, 0.0f);
    glm::dvec3 reflected(0.0);
    for (int s = 0; s < (1 << 14); ++s) {
        PixelSampler rng(3, 9, static_cast<std::uint32_t>(s), 2);
        const BsdfSample bs = bsdf.sample(wo, rng.next2D());
        if (bs.valid) reflected += glm::dvec3(bs.weight);
    }
    reflected /= static_cast<double>(1 << 14);
    const glm::vec3 f = thinfilm::fresnel(0.8f, 1.8f, 400.0f, glm::vec3(0.04f));
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(reflected[c], f[c], 0.01 + 0.05 * f[c]) << c;
    EXPECT_GT(std::max({f.r, f.g, f.b}) - std::min({f.r, f.g, f.b}), 0.05f);
}

double sampledAlbedo(const GltfBsdf& bsdf, const glm::vec3& wo, int c, int n = 1 << 15) {
    double mean = 0.0;
    for (int s = 0; s < n; ++s) {
        PixelSampler rng(17, 4, static_cast<std::uint32_t>(s), 91);
        const BsdfSample bs = bsdf.sample(wo, rng.next2D());
        if (bs.valid) mean += bs.weight[c];
    }
    return mean / n;
}

TEST(IridescenceBsdf, WhiteFurnaceAtMostOne) {
    // White diffuse and white metal under strong films (index 2.0, up to a quarter of the light
    // reflected in some channels): no channel above 1 (within 1%, the film's albedo under a rough
    // lobe being estimated at one or two angles: measured at most 1.0053, at roughness 0.4 and
    // cos 0.1 under 500 nm), and the strongest channel near 1. The others keep less, as the
    // specification's rgb_mix says: the base under the film keeps 1 - max(F) of every channel
    // (0.77 at least here). The white metal's film Fresnel is 1: it keeps what it kept without.
    for (float metallic : {0.0f, 1.0f}) {
        for (float roughness : {0.05f, 0.4f, 0.8f, 1.0f}) {
            for (float thickness : {250.0f, 500.0f}) {
                const GltfBsdf bsdf(
                    filmOn(glm::vec3(1.0f), metallic, roughness, 1.0f, 2.0f, thickness));
                for (float cosO : {1.0f, 0.6f, 0.3f, 0.1f}) {
                    double strongest = 0.0;
                    for (int c = 0; c < 3; ++c) {
                        const double a = sampledAlbedo(bsdf, direction(cosO, 0.0f), c);
                        strongest = std::max(strongest, a);
                        EXPECT_LE(a, 1.01)
                            << "metallic " << metallic << " roughness " << roughness
                            << " thickness " << thickness << " cos " << cosO << " channel " << c;
                        EXPECT_GE(a, metallic > 0.0f ? 0.99 : 0.75);
                    }
                    EXPECT_GE(strongest, 0.97)
                        << "metallic " << metallic << " roughness " << roughness << " thickness "
                        << thickness << " cos " << cosO;
                }
            }
        }
    }
}

TEST(IridescenceBsdf, FilmOnGlassColoursItsReflectionAndKeepsEnergyAtMostOne) {
    // Smooth white glass, thin and as a volume seen from outside, under 400 nm of index 1.8: the
    // reflection is the film's Fresnel; reflection plus transmission stays at most 1 in every
    // channel, the strongest near 1 (the rest is transmitted as 1 - the strongest reflectance).
    // From inside a volume the film is not seen: exactly the plain glass.
    for (bool thin : {true, false}) {
        BsdfInputs in = filmOn(glm::vec3(1.0f), 0.0f, 0.02f, 1.0f, 1.8f, 400.0f);
        in.transmission = 1.0f;
        in.thinWalled = thin;
        in.eta = 1.5f;
        const GltfBsdf bsdf(in);
        const glm::vec3 wo = direction(0.7f, 0.0f);
        glm::dvec3 reflected(0.0), total(0.0);
        const int n = 1 << 15;
        for (int s = 0; s < n; ++s) {
            PixelSampler rng(5, 1, static_cast<std::uint32_t>(s), 7);
            const BsdfSample bs = bsdf.sample(wo, rng.next2D());
            if (!bs.valid) continue;
            // Refraction into the volume carries radiance's 1 / eta^2: energy is eta^2 that.
            if (bs.wi.z > 0.0f) reflected += glm::dvec3(bs.weight);
            total += glm::dvec3(bs.weight) * (bs.wi.z < 0.0f && !thin ? 1.5 * 1.5 : 1.0);
        }
        total /= static_cast<double>(n);
        reflected /= static_cast<double>(n);
        const glm::vec3 f = thinfilm::fresnel(0.7f, 1.8f, 400.0f, glm::vec3(0.04f));
        const double strongest = std::max({total.r, total.g, total.b});
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(reflected[c], f[c], 0.01 + 0.05 * f[c]) << "thin " << thin << " " << c;
            EXPECT_LE(total[c], 1.005) << "thin " << thin << " " << c;
        }
        EXPECT_GE(strongest, 0.98)
            << "thin " << thin << ": " << total.r << " " << total.g << " " << total.b;

        if (thin) continue;  // a thin sheet has the film on both sides
        BsdfInputs inside = in;
        inside.eta = 1.0f / 1.5f;
        BsdfInputs plainInside = inside;
        plainInside.iridescence = 0.0f;
        const GltfBsdf a(inside), b(plainInside);
        for (int k = 0; k < 8; ++k) {
            const glm::vec3 wi = direction(0.9f - 0.25f * k, 0.5f * k);
            EXPECT_EQ(a.eval(wo, wi), b.eval(wo, wi));
        }
    }
}

std::vector<BsdfInputs> filmMaterials() {
    std::vector<BsdfInputs> out;
    out.push_back(filmOn(glm::vec3(0.2f, 0.5f, 0.8f), 0.0f, 0.3f, 1.0f, 1.4f, 380.0f));
    out.push_back(filmOn(glm::vec3(0.9f, 0.7f, 0.4f), 1.0f, 0.5f, 0.7f, 1.9f, 600.0f));
    BsdfInputs coated = filmOn(glm::vec3(0.5f), 0.5f, 0.2f, 1.0f, 1.6f, 300.0f);
    coated.clearcoat = 1.0f;
    coated.clearcoatRoughness = 0.1f;
    out.push_back(coated);
    return out;
}

TEST(IridescenceBsdf, PdfIntegratesToTheValidSampleFractionAndWeightsAreReciprocal) {
    for (const BsdfInputs& in : filmMaterials()) {
        const GltfBsdf bsdf(in);
        const glm::vec3 wo = direction(0.6f, 0.3f);
        const double total =
            integrateHemisphere([&](const glm::vec3& wi) { return bsdf.pdf(wo, wi); });
        const double valid = test::validSampleFraction(
            [&](PixelSampler& rng) { return bsdf.sample(wo, rng.next2D()); }, 1 << 16);
        EXPECT_NEAR(total, valid, 0.01);
        for (std::uint32_t s = 0; s < 512; ++s) {
            PixelSampler rng(1, 2, s, 5);
            const BsdfSample bs = bsdf.sample(wo, rng.next2D());
            if (!bs.valid) continue;
            const glm::vec3 expected = bsdf.eval(wo, bs.wi) * bs.wi.z / bs.pdf;
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(bs.weight[c], expected[c], 1e-4f * (1.0f + expected[c]));
        }
        double worst = 0.0;
        for (int i = 0; i < 12; ++i)
            for (int j = 0; j < 12; ++j)
                for (int k = 0; k < 8; ++k) {
                    const glm::vec3 w1 = direction((i + 0.5f) / 12.0f, 0.3f);
                    const glm::vec3 w2 = direction((j + 0.5f) / 12.0f, 0.3f + 0.785f * k);
                    const glm::vec3 f12 = bsdf.eval(w1, w2), f21 = bsdf.eval(w2, w1);
                    for (int c = 0; c < 3; ++c)
                        worst = std::max(
                            worst, std::abs(static_cast<double>(f12[c] - f21[c])) / (1.0 + f12[c]));
                }
        EXPECT_LT(worst, 1e-5);
    }
}

}  // namespace
}  // namespace gabortrace
