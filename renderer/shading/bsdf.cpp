#include "shading/bsdf.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "sampling/sampling.h"
#include "shading/anisotropic_albedo.h"
#include "shading/beckmann.h"
#include "shading/bsdf_sheen.h"
#include "shading/coat_compensation.h"
#include "shading/ggx_tables.h"
#include "shading/thin_film.h"

namespace gabortrace {
namespace ggx {

float alphaFromRoughness(float roughness) {
    const float r = std::clamp(roughness, 0.0f, 1.0f);
    return std::max(r * r, kMinAlpha);
}

float ndf(float cosThetaH, float alpha) {
    if (cosThetaH <= 0.0f) return 0.0f;
    const float a2 = alpha * alpha;
    const float d = cosThetaH * cosThetaH * (a2 - 1.0f) + 1.0f;
    return a2 / (kPi * d * d);
}

float lambda(float cosTheta, float alpha) {
    const float c2 = cosTheta * cosTheta;
    if (c2 >= 1.0f) return 0.0f;
    if (c2 <= 0.0f) return 1e30f;
    const float tan2 = (1.0f - c2) / c2;
    return 0.5f * (std::sqrt(1.0f + alpha * alpha * tan2) - 1.0f);
}

glm::vec3 sampleVisibleNormal(const glm::vec3& wo, float alpha, glm::vec2 u) {
    return sampleVisibleNormal(wo, alpha, alpha, u);
}

float ndf(const glm::vec3& h, float alphaX, float alphaY) {
    if (h.z <= 0.0f) return 0.0f;
    const float x = h.x / alphaX, y = h.y / alphaY;
    const float d = x * x + y * y + h.z * h.z;
    return 1.0f / (kPi * alphaX * alphaY * d * d);
}

float lambda(const glm::vec3& w, float alphaX, float alphaY) {
    const float c2 = w.z * w.z;
    if (c2 <= 0.0f) return 1e30f;
    const float t = (alphaX * alphaX * w.x * w.x + alphaY * alphaY * w.y * w.y) / c2;
    return 0.5f * (std::sqrt(1.0f + t) - 1.0f);
}

float reflectionPdf(const glm::vec3& wo, const glm::vec3& wi, float alphaX, float alphaY) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    const glm::vec3 h = glm::normalize(wo + wi);
    const float g1 = 1.0f / (1.0f + lambda(wo, alphaX, alphaY));
    return g1 * ndf(h, alphaX, alphaY) / (4.0f * wo.z);
}

glm::vec3 sampleVisibleNormal(const glm::vec3& wo, float alphaX, float alphaY, glm::vec2 u) {
    // Stretch the view direction to the hemisphere configuration, sample the projected
    // disk (warped toward the visible half), and unstretch.
    const glm::vec3 vh = glm::normalize(glm::vec3(alphaX * wo.x, alphaY * wo.y, wo.z));
    const float lensq = vh.x * vh.x + vh.y * vh.y;
    const glm::vec3 t1 = lensq > 0.0f ? glm::vec3(-vh.y, vh.x, 0.0f) / std::sqrt(lensq)
                                      : glm::vec3(1.0f, 0.0f, 0.0f);
    const glm::vec3 t2 = glm::cross(vh, t1);
    const float r = std::sqrt(u.x);
    const float phi = 2.0f * kPi * u.y;
    const float p1 = r * std::cos(phi);
    const float s = 0.5f * (1.0f + vh.z);
    const float p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * r * std::sin(phi);
    const glm::vec3 nh =
        p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
    return glm::normalize(glm::vec3(alphaX * nh.x, alphaY * nh.y, std::max(1e-7f, nh.z)));
}

float reflectionPdf(const glm::vec3& wo, const glm::vec3& wi, float alpha) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    const glm::vec3 h = glm::normalize(wo + wi);
    // D_wo(h) = G1(wo) D(h) (wo.h) / wo.z, times the reflection Jacobian 1 / (4 wo.h).
    const float g1 = 1.0f / (1.0f + lambda(wo.z, alpha));
    return g1 * ndf(h.z, alpha) / (4.0f * wo.z);
}

float directionalAlbedo(float cosThetaO, float roughness, float f0) {
    return directionalAlbedo(shippedTables(), cosThetaO, roughness, f0);
}

float averageAlbedo(float roughness, float f0) {
    return averageAlbedo(shippedTables(), roughness, f0);
}

float visibleNormalShare(float cosThetaO, float roughness, bool metal) {
    return visibleNormalShare(shippedTables(), cosThetaO, roughness, metal);
}

}  // namespace ggx

namespace {
// The coat's f0: KHR_materials_clearcoat fixes its index of refraction at 1.5.
constexpr float kCoatF0 = 0.04f;
// Azimuths per cosine node in the means of an anisotropic lobe's albedo (a quarter turn).
constexpr int kAnisotropyAzimuths = 8;
}  // namespace

GltfBsdf::GltfBsdf(const glm::vec3& baseColor, float metallic, float roughness,
                   float specularWeight)
    : GltfBsdf(BsdfInputs{baseColor, metallic, roughness, specularWeight}) {}

GltfBsdf::GltfBsdf(const BsdfInputs& in)
    : baseColor_(glm::clamp(in.baseColor, glm::vec3(0.0f), glm::vec3(1.0f))),
      metallic_(std::clamp(in.metallic, 0.0f, 1.0f)),
      roughness_(std::clamp(in.roughness, 0.0f, 1.0f)),
      alpha_(ggx::alphaFromRoughness(in.roughness)),
      specularWeight_(std::clamp(in.specularWeight, 0.0f, 1.0f)),
      specularF0_(glm::clamp(in.specularF0, glm::vec3(0.0f), glm::vec3(1.0f))),
      specularF0Max_(std::max({specularF0_.r, specularF0_.g, specularF0_.b})),
      clearcoat_(std::clamp(in.clearcoat, 0.0f, 1.0f)),
      coatRoughness_(std::clamp(in.clearcoatRoughness, 0.0f, 1.0f)),
      coatAlpha_(ggx::alphaFromRoughness(in.clearcoatRoughness)),
      coatFrame_(Frame::fromNormal(glm::normalize(in.clearcoatNormal))),
      coatTilted_(in.clearcoatNormal != glm::vec3(0.0f, 0.0f, 1.0f)),
      opaqueWeight_((1.0f - metallic_) * (1.0f - std::clamp(in.transmission, 0.0f, 1.0f))),
      glassWeight_((1.0f - metallic_) * std::clamp(in.transmission, 0.0f, 1.0f)),
      glass_(GlassInputs{roughness_, in.eta, in.thinWalled, baseColor_, specularWeight_,
                         specularF0Max_, in.iridescence, in.iridescenceIor, in.iridescenceThickness,
                         specularWeight_ * specularF0_}),
      sheenColor_(glm::clamp(in.sheenColor, glm::vec3(0.0f), glm::vec3(1.0f))),
      sheenMax_(std::max({sheenColor_.r, sheenColor_.g, sheenColor_.b})),
      sheenRoughness_(std::clamp(in.sheenRoughness, 0.0f, 1.0f)),
      sheenAlpha_(sheen::alphaFromRoughness(in.sheenRoughness)) {
    if (in.iridescence > 0.0f && in.iridescenceThickness > 0.0f) {
        iridescence_ = std::clamp(in.iridescence, 0.0f, 1.0f);
        filmIor_ = std::max(in.iridescenceIor, 1.0f);
        filmThickness_ = in.iridescenceThickness;
        dielectricFilmF0_ = specularWeight_ * specularF0_;
    }
    if (in.anisotropy > 0.0f && glm::length(in.anisotropyDirection) > 0.0f) {
        const float s = std::clamp(in.anisotropy, 0.0f, 1.0f);
        anisotropic_ = true;
        alphaB_ = alpha_;
        alphaT_ = alpha_ + (1.0f - alpha_) * s * s;
        anisotropyDirection_ = glm::normalize(in.anisotropyDirection);
    }
    if (!anisotropic_) reliefShare_ = std::clamp(in.reliefShare, 0.0f, 1.0f);
    // The visible-normal shares and the coat's loss table of an anisotropic lobe: those of the
    // isotropic lobe of the same mean alpha (sqrt(alpha_t alpha_b)).
    lobeRoughness_ =
        anisotropic_ ? std::min(1.0f, std::sqrt(std::sqrt(alphaT_ * alphaB_))) : roughness_;
    dielectricAvg_ = specularWeight_ * ggx::averageAlbedo(lobeRoughness_, specularF0Max_);
    metalAvg_ = ggx::averageAlbedo(lobeRoughness_, 1.0f);
    diffuseAvg_ = 1.0f - dielectricAvg_;
    // Kulla-Conty: the multiply-scattered energy of a tinted conductor is scaled by
    // F_ms = F_avg^2 E_avg / (1 - F_avg (1 - E_avg)), with F_avg = f0 + (1 - f0) / 21 for
    // Schlick's Fresnel (mixed with the film's mean, 2 integral of F mu dmu, under a film).
    glm::vec3 fAvg = baseColor_ + (glm::vec3(1.0f) - baseColor_) / 21.0f;
    const bool filmOnMetal = iridescence_ > 0.0f && metallic_ > 0.0f;
    const bool filmOnDielectric = iridescence_ > 0.0f && opaqueWeight_ > 0.0f;
    if (clearcoat_ > 0.0f || filmOnDielectric || filmOnMetal || anisotropic_) {
        // The mean of a product is not the product of the means: integrate it, at the tables'
        // own nodes, so the diffuse base under the coat (or under a film, whose albedo is no
        // table's) keeps exactly what the layers over it leave. An anisotropic lobe's albedo
        // depends on the azimuth too (anisotropic_albedo.h): its means are integrated over both.
        // A pure function of the layers' constants, which a material without textures repeats
        // at every hit: one remembered result per thread spares the integration (up to 96
        // thin-film evaluations under a film) where nothing changed since the last hit.
        const LayerMeansKey key = {anisotropic_ ? 1.0f : 0.0f,
                                   alphaT_,
                                   alphaB_,
                                   roughness_,
                                   specularWeight_,
                                   specularF0Max_,
                                   clearcoat_,
                                   coatRoughness_,
                                   iridescence_,
                                   filmIor_,
                                   filmThickness_,
                                   dielectricFilmF0_.r,
                                   dielectricFilmF0_.g,
                                   dielectricFilmF0_.b,
                                   filmOnMetal ? 1.0f : 0.0f,
                                   filmOnMetal ? baseColor_.r : 0.0f,
                                   filmOnMetal ? baseColor_.g : 0.0f,
                                   filmOnMetal ? baseColor_.b : 0.0f};
        thread_local LayerMeansMemo memo;
        if (!memo.valid || memo.key != key) {
            memo.means = integrateLayerMeans(filmOnMetal);
            memo.key = key;
            memo.valid = true;
        }
        const double sum = memo.means.diffuse, dielectric = memo.means.dielectric,
                     metal = memo.means.metal;
        const glm::dvec3 filmAvg = memo.means.filmOnMetal;
        diffuseAvg_ = static_cast<float>(sum);
        if (anisotropic_) {
            dielectricAvg_ = static_cast<float>(dielectric);
            metalAvg_ = static_cast<float>(metal);
        }
        if (filmOnMetal) fAvg = glm::mix(fAvg, glm::vec3(filmAvg), iridescence_);
    }
    if (clearcoat_ > 0.0f && metallic_ > 0.0f) {
        // Tinted by the metal's mean Fresnel (exact for white), as its multiple scattering.
        coatLossAvg_ = clearcoat_ * coat::metalLossAverage(lobeRoughness_, coatRoughness_);
        coatLossTint_ = metallic_ * (baseColor_ + (glm::vec3(1.0f) - baseColor_) / 21.0f);
    }
    const glm::vec3 fMs = fAvg * fAvg * metalAvg_ / (glm::vec3(1.0f) - fAvg * (1.0f - metalAvg_));
    metalMsScale_ = fMs / (kPi * std::max(1.0f - metalAvg_, 1e-6f));
}

GltfBsdf::LayerMeans GltfBsdf::integrateLayerMeans(bool filmOnMetal) const {
    const int phiNodes = anisotropic_ ? kAnisotropyAzimuths : 1;
    double sum = 0.0, dielectric = 0.0, metal = 0.0;
    glm::dvec3 filmAvg(0.0);
    for (int i = 0; i < ggx::kMuBins; ++i) {
        const float mu = (static_cast<float>(i) + 0.5f) / ggx::kMuBins;
        const float sinTheta = std::sqrt(1.0f - mu * mu);
        const double weight = 2.0 * mu / (ggx::kMuBins * phiNodes);
        for (int j = 0; j < phiNodes; ++j) {
            // Azimuths in the lobe's own frame over a quarter turn: its albedo is symmetric.
            const float phi = (static_cast<float>(j) + 0.5f) * (0.5f * kPi / phiNodes);
            const glm::vec3 w(sinTheta * std::cos(phi), sinTheta * std::sin(phi), mu);
            const ggx::AlbedoTerms terms = lobeAlbedo(w, true);
            const float es = dielectricAlbedo(terms, mu);
            sum += weight * (1.0 - es) * (1.0 - coatAlbedo(mu));
            dielectric += weight * es;
            metal += weight * terms.at(1.0f);
        }
        if (filmOnMetal)
            filmAvg += glm::dvec3(thinfilm::fresnel(mu, filmIor_, filmThickness_, baseColor_)) *
                       (2.0 * mu / ggx::kMuBins);
    }
    return {sum, dielectric, metal, filmAvg};
}

glm::vec3 GltfBsdf::dielectricFresnel(float voh) const {
    const float c5 = std::pow(1.0f - voh, 5.0f);
    const glm::vec3 schlick =
        specularWeight_ * (specularF0_ + (glm::vec3(1.0f) - specularF0_) * c5);
    if (iridescence_ <= 0.0f) return schlick;
    // The extension's iridescent_dielectric_layer: the film over specular times the f0 colour.
    return glm::mix(schlick, thinfilm::fresnel(voh, filmIor_, filmThickness_, dielectricFilmF0_),
                    iridescence_);
}

glm::vec3 GltfBsdf::metalFresnel(float voh) const {
    const float c5 = std::pow(1.0f - voh, 5.0f);
    const glm::vec3 schlick = baseColor_ + (glm::vec3(1.0f) - baseColor_) * c5;
    if (iridescence_ <= 0.0f) return schlick;
    return glm::mix(schlick, thinfilm::fresnel(voh, filmIor_, filmThickness_, baseColor_),
                    iridescence_);
}

float GltfBsdf::filmAngle(const ggx::AlbedoTerms& terms, float mu) {
    if (!(terms.a > 0.0f)) return mu;
    // The tables hold bin centres and clamp beyond the outer ones: the angle is taken as mu less
    // the table's own shortfall, so a smooth lobe (whose v.h is mu) gets mu itself; the fifth
    // root would otherwise turn the last centre's (1 - 0.984)^5 into a v.h of 0.984 at normal
    // incidence (seen as 1% too much energy in the white furnace under a 500 nm film).
    constexpr float kFirst = 0.5f / ggx::kMuBins, kLast = 1.0f - 0.5f / ggx::kMuBins;
    const float x = 1.0f - std::pow(std::clamp(terms.b / terms.a, 0.0f, 1.0f), 0.2f);
    return std::clamp(mu - (std::clamp(mu, kFirst, kLast) - x), 0.0f, 1.0f);
}

float GltfBsdf::dielectricAlbedo(const ggx::AlbedoTerms& terms, float mu) const {
    const float schlick = specularWeight_ * terms.at(specularF0Max_);
    if (iridescence_ <= 0.0f) return schlick;
    // The lobe's albedo with the film's Fresnel: E(1) F(x) at the v.h where Schlick's would give
    // the table's albedo (exact for a smooth lobe, and for any lobe where F is Schlick's).
    const float x = filmAngle(terms, mu);
    glm::vec3 f = thinfilm::fresnel(x, filmIor_, filmThickness_, dielectricFilmF0_);
    if (mu - x > 1e-3f) {
        // Toward normal incidence a rough lobe's v.h spreads from below x up to mu: the larger of
        // the two Fresnels (one angle alone gave a white furnace 1.2% too much under a 500 nm
        // film at roughness 0.4, normal incidence).
        f = glm::max(f, thinfilm::fresnel(mu, filmIor_, filmThickness_, dielectricFilmF0_));
    }
    const float film = terms.a * std::max({f.r, f.g, f.b});
    return schlick + iridescence_ * (film - schlick);
}

float GltfBsdf::coatAlbedo(float mu) const {
    return clearcoat_ * ggx::directionalAlbedo(std::max(mu, 0.0f), coatRoughness_, kCoatF0);
}

float GltfBsdf::coatCosine(const glm::vec3& w) const {
    return coatTilted_ ? glm::dot(w, coatFrame_.n) : w.z;
}

glm::vec3 GltfBsdf::toCoat(const glm::vec3& w) const {
    return coatTilted_ ? coatFrame_.toLocal(w) : w;
}

glm::vec3 GltfBsdf::eval(const glm::vec3& wo, const glm::vec3& wi) const {
    if (wo.z <= 0.0f || wi.z == 0.0f) return glm::vec3(0.0f);
    if (wi.z < 0.0f) {
        // Only the glass transmits; light crosses the coat once, on wo's side.
        if (glassWeight_ <= 0.0f) return glm::vec3(0.0f);
        const OutgoingTerms& o = outgoing(wo);
        return glassWeight_ * (1.0f - o.coat) * o.sheen * glass_.eval(wo, wi);
    }
    const OutgoingTerms& o = outgoing(wo);
    const glm::vec3 h = glm::normalize(wo + wi);
    const float voh = std::max(0.0f, glm::dot(wo, h));
    float microfacet;
    if (anisotropic_) {
        // The albedo scaling and the compensation take the anisotropic lobe's own albedo
        // (lobeAlbedo).
        const glm::vec3 ao = toAnisotropic(wo), ai = toAnisotropic(wi);
        const float g2 =
            1.0f / (1.0f + ggx::lambda(ao, alphaT_, alphaB_) + ggx::lambda(ai, alphaT_, alphaB_));
        microfacet = ggx::ndf(toAnisotropic(h), alphaT_, alphaB_) * g2 / (4.0f * wo.z * wi.z);
    } else {
        const float g2 = 1.0f / (1.0f + ggx::lambda(wo.z, alpha_) + ggx::lambda(wi.z, alpha_));
        microfacet = ggx::ndf(h.z, alpha_) * g2 / (4.0f * wo.z * wi.z);
        if (reliefShare_ > 0.0f) {
            float d = ggx::ndf(h.z, alpha_);
            float lo = ggx::lambda(wo.z, alpha_), li = ggx::lambda(wi.z, alpha_);
            // The relief's share Beckmann of the same alpha: the slopes' distribution is the
            // mixture, and so is Smith's Lambda (a linear functional of it), one for both.
            const float s = reliefShare_;
            d = (1.0f - s) * d + s * beckmann::ndf(h.z, alpha_);
            lo = (1.0f - s) * lo + s * beckmann::lambda(wo.z, alpha_);
            li = (1.0f - s) * li + s * beckmann::lambda(wi.z, alpha_);
            microfacet = d / ((1.0f + lo + li) * 4.0f * wo.z * wi.z);
        }
    }

    // What the coat leaves the layers below it (1 without a coat): the diffuse base's share
    // in the reciprocal product form, the specular lobes' by the larger of the two albedos.
    const float coatIn = clearcoat_ > 0.0f ? coatAlbedo(coatCosine(wi)) : 0.0f;
    const float specularThrough = 1.0f - std::max(o.coat, coatIn);
    const float diffuseThrough = (1.0f - o.coat) * (1.0f - coatIn);

    glm::vec3 f(0.0f);
    const ggx::AlbedoTerms albedoIn = lobeAlbedo(wi);
    if (glassWeight_ > 0.0f) f += glassWeight_ * specularThrough * glass_.eval(wo, wi);
    if (opaqueWeight_ > 0.0f) {
        // fresnel_mix: the layer's Fresnel per channel; the base keeps what the strongest
        // channel's albedo leaves, so no channel exceeds 1.
        const glm::vec3 spec = dielectricFresnel(voh) * microfacet;
        const float eo = o.dielectric;
        const float ei = dielectricAlbedo(albedoIn, wi.z);
        const float base = std::max(0.0f, 1.0f - eo) * std::max(0.0f, 1.0f - ei) * diffuseThrough /
                           std::max(diffuseAvg_, 1e-6f);
        f += opaqueWeight_ * (spec * specularThrough + baseColor_ * (kInvPi * base));
    }
    if (metallic_ > 0.0f) {
        const glm::vec3 fresnel = metalFresnel(voh);
        const float eo = o.metal;
        const float ei = albedoIn.at(1.0f);
        const float ms = std::max(0.0f, 1.0f - eo) * std::max(0.0f, 1.0f - ei);
        f += metallic_ * (fresnel * microfacet + metalMsScale_ * ms) * specularThrough;
    }
    if (coatLossAvg_ > 0.0f && o.coatLoss > 0.0f) {
        // L(wo) L(wi) / (pi mean(L)) integrates to L(wo) over wi: what the coat's attenuation of
        // the metal took, back (reciprocal).
        const float li =
            clearcoat_ * coat::metalLoss(coatCosine(wi), lobeRoughness_, coatRoughness_);
        f += coatLossTint_ * (o.coatLoss * li / (kPi * coatLossAvg_));
    }
    if (sheenMax_ > 0.0f) {
        // The sheen over everything but the coat, reciprocal: the rest scaled by the smaller
        // of its albedo scalings, the sheen itself under the coat as a specular lobe.
        const float scaleIn =
            std::max(0.0f, 1.0f - sheenMax_ * sheen::directionalAlbedo(wi.z, sheenRoughness_));
        f = f * std::min(o.sheen, scaleIn) +
            sheenColor_ * (sheen::brdf(wo, wi, sheenAlpha_) * specularThrough);
    }
    if (clearcoat_ > 0.0f) {
        const glm::vec3 co = toCoat(wo), ci = toCoat(wi);
        if (co.z > 0.0f && ci.z > 0.0f) {
            const glm::vec3 hc = glm::normalize(co + ci);
            const float c5c = std::pow(1.0f - std::max(0.0f, glm::dot(co, hc)), 5.0f);
            const float g2c =
                1.0f / (1.0f + ggx::lambda(co.z, coatAlpha_) + ggx::lambda(ci.z, coatAlpha_));
            // Divided by wi.z, not ci.z: the integrator weights by the base frame's cosine, and
            // a coat with a normal of its own reflects as its own frame says (its energy kept;
            // reciprocal where the two normals agree).
            f += glm::vec3(clearcoat_ * (kCoatF0 + (1.0f - kCoatF0) * c5c) *
                           ggx::ndf(hc.z, coatAlpha_) * g2c / (4.0f * co.z * wi.z));
        }
    }
    return f;
}

const GltfBsdf::OutgoingTerms& GltfBsdf::outgoing(const glm::vec3& wo) const {
    if (outgoing_.wo == wo) return outgoing_;
    OutgoingTerms& o = outgoing_;
    o.wo = wo;
    const float cosThetaO = wo.z;
    const ggx::AlbedoTerms albedo = lobeAlbedo(wo);
    o.dielectric = dielectricAlbedo(albedo, cosThetaO);
    o.metal = albedo.at(1.0f);
    const float coatCos = clearcoat_ > 0.0f ? coatCosine(wo) : 0.0f;
    o.coat = coatCos > 0.0f ? coatAlbedo(coatCos) : 0.0f;
    o.coatLoss = coatLossAvg_ > 0.0f
                     ? clearcoat_ * coat::metalLoss(coatCos, lobeRoughness_, coatRoughness_)
                     : 0.0f;
    const float sheenAlbedo =
        sheenMax_ > 0.0f ? sheen::directionalAlbedo(cosThetaO, sheenRoughness_) : 0.0f;
    // Clamped: the sheen's albedo exceeds 1 at grazing angles when it is smooth.
    o.sheen = std::max(0.0f, 1.0f - sheenMax_ * sheenAlbedo);
    // Energy of the specular lobes (dielectric layer, metal with its multiple scattering) and
    // of the diffuse base; each specular lobe sends visibleNormalShare of its energy to the
    // visible normals and the rest, with the base, to the cosine lobe. The coat is one more
    // dielectric layer (the f0 = 0.04 table is its own), over what it leaves the rest.
    float spec = opaqueWeight_ * o.dielectric *
                 ggx::visibleNormalShare(cosThetaO, lobeRoughness_, /*metal=*/false);
    float total = spec + opaqueWeight_ * (1.0f - o.dielectric) * luminance(baseColor_);
    float glass = glassWeight_ > 0.0f ? glassWeight_ * glass_.energyEstimate(wo) : 0.0f;
    total += glass;
    if (metallic_ > 0.0f) {
        glm::vec3 metalSs(albedo.at(baseColor_.r), albedo.at(baseColor_.g),
                          albedo.at(baseColor_.b));
        if (iridescence_ > 0.0f)
            metalSs = glm::mix(metalSs,
                               albedo.a * thinfilm::fresnel(filmAngle(albedo, cosThetaO), filmIor_,
                                                            filmThickness_, baseColor_),
                               iridescence_);
        const float metal = luminance(metalSs) + luminance(metalMsScale_) * kPi * (1.0f - o.metal) *
                                                     std::max(1.0f - metalAvg_, 1e-6f);
        spec +=
            metallic_ * metal * ggx::visibleNormalShare(cosThetaO, lobeRoughness_, /*metal=*/true);
        total += metallic_ * metal;
    }
    if (sheenMax_ > 0.0f) {
        // The sheen's energy goes to the cosine lobe, which samples it.
        spec *= o.sheen;
        glass *= o.sheen;
        total = total * o.sheen + luminance(sheenColor_) * sheenAlbedo;
    }
    float coatSpec = 0.0f;
    if (o.coat > 0.0f) {
        spec *= 1.0f - o.coat;
        glass *= 1.0f - o.coat;
        // The metal's energy the coat's attenuation returns goes to the cosine lobe.
        total = total * (1.0f - o.coat) + o.coat + o.coatLoss * luminance(coatLossTint_);
        coatSpec = o.coat * ggx::visibleNormalShare(coatCos, coatRoughness_, /*metal=*/false);
    }
    o.coatProbability = 0.0f;
    o.glassProbability = 0.0f;
    if (!(total > 0.0f)) {
        o.specularProbability = 0.5f;
    } else {
        // At least 2% to a lobe's visible normals wherever it wants any: a mostly diffuse
        // material's highlight must not rest on the cosine lobe's density alone.
        o.specularProbability = spec <= 0.0f ? 0.0f : std::clamp(spec / total, 0.02f, 1.0f);
        if (coatSpec > 0.0f) o.coatProbability = std::clamp(coatSpec / total, 0.02f, 1.0f);
        if (glass > 0.0f) o.glassProbability = std::clamp(glass / total, 0.02f, 1.0f);
        const float all = o.specularProbability + o.coatProbability + o.glassProbability;
        if (all > 1.0f) {
            // The last lobe takes what the others leave, so the shares sum to 1 exactly.
            o.specularProbability /= all;
            if (o.glassProbability > 0.0f) {
                o.coatProbability /= all;
                o.glassProbability =
                    std::max(0.0f, 1.0f - o.specularProbability - o.coatProbability);
            } else {
                o.coatProbability = 1.0f - o.specularProbability;
            }
        }
    }
    return o;
}

BsdfSample GltfBsdf::sample(const glm::vec3& wo, glm::vec2 u) const {
    if (wo.z <= 0.0f) return {};
    const OutgoingTerms& o = outgoing(wo);
    const float ps = o.specularProbability, pc = o.coatProbability, pg = o.glassProbability;
    float lobe;  // a uLobe inside the chosen lobe's interval
    if (u.x < ps) {
        u.x = u.x / ps;
        lobe = 0.0f;
    } else if (u.x < ps + pc) {
        u.x = (u.x - ps) / pc;
        lobe = ps;
    } else if (u.x < ps + pc + pg) {
        u.x = (u.x - ps - pc) / pg;
        lobe = ps + pc;
    } else {
        u.x = (u.x - ps - pc - pg) / (1.0f - ps - pc - pg);
        lobe = 1.0f;
    }
    u.x = std::min(u.x, 0x1.fffffep-1f);  // rounding must not reach 1
    return sample(wo, lobe, u);
}

float GltfBsdf::basePdf(const OutgoingTerms& o, const glm::vec3& wo, const glm::vec3& wi) const {
    const float ps = o.specularProbability, pc = o.coatProbability, pg = o.glassProbability;
    const float glass = pg > 0.0f ? pg * glass_.pdf(wo, wi) : 0.0f;
    if (wi.z < 0.0f) return glass;
    float p = ps * specularPdf(wo, wi) +
              std::max(0.0f, 1.0f - ps - pc - pg) * cosineHemispherePdf(wi.z) + glass;
    if (pc > 0.0f) p += pc * ggx::reflectionPdf(toCoat(wo), toCoat(wi), coatAlpha_);
    return p;
}

ggx::AlbedoTerms GltfBsdf::lobeAlbedo(const glm::vec3& w, bool lobeFrame) const {
    if (!anisotropic_) return ggx::albedoTerms(ggx::shippedTables(), w.z, roughness_);
    const glm::vec3 a = lobeFrame ? w : toAnisotropic(w);
    return ggx::anisotropicAlbedoTerms(a.z, std::atan2(a.y, a.x), alphaT_, alphaB_);
}

glm::vec3 GltfBsdf::toAnisotropic(const glm::vec3& w) const {
    const glm::vec2 d = anisotropyDirection_;
    return {w.x * d.x + w.y * d.y, -w.x * d.y + w.y * d.x, w.z};
}

glm::vec3 GltfBsdf::fromAnisotropic(const glm::vec3& w) const {
    const glm::vec2 d = anisotropyDirection_;
    return {w.x * d.x - w.y * d.y, w.x * d.y + w.y * d.x, w.z};
}

float GltfBsdf::specularPdf(const glm::vec3& wo, const glm::vec3& wi) const {
    if (anisotropic_)
        return ggx::reflectionPdf(toAnisotropic(wo), toAnisotropic(wi), alphaT_, alphaB_);
    const float p = ggx::reflectionPdf(wo, wi, alpha_);
    if (reliefShare_ <= 0.0f) return p;
    return (1.0f - reliefShare_) * p + reliefShare_ * beckmann::reflectionPdf(wo, wi, alpha_);
}

float GltfBsdf::pdf(const glm::vec3& wo, const glm::vec3& wi) const {
    if (wo.z <= 0.0f || wi.z == 0.0f) return 0.0f;
    if (wi.z < 0.0f && glassWeight_ <= 0.0f) return 0.0f;
    return basePdf(outgoing(wo), wo, wi);
}

BsdfSample GltfBsdf::sample(const glm::vec3& wo, float uLobe, glm::vec2 u) const {
    BsdfSample s;
    if (wo.z <= 0.0f) return s;
    const OutgoingTerms& o = outgoing(wo);
    const float ps = o.specularProbability, pc = o.coatProbability, pg = o.glassProbability;
    if (uLobe < ps) {
        glm::vec3 h;
        if (anisotropic_) {
            h = fromAnisotropic(ggx::sampleVisibleNormal(toAnisotropic(wo), alphaT_, alphaB_, u));
        } else if (u.x < reliefShare_) {
            // The relief's Beckmann share, from its area-weighted normals; u.x rescaled to it.
            h = beckmann::sampleNormal(alpha_, {u.x / reliefShare_, u.y});
            if (!(glm::dot(wo, h) > 0.0f)) return s;
        } else {
            u.x = reliefShare_ > 0.0f ? (u.x - reliefShare_) / (1.0f - reliefShare_) : u.x;
            h = ggx::sampleVisibleNormal(wo, alpha_, {std::min(u.x, 0x1.fffffep-1f), u.y});
        }
        s.wi = 2.0f * glm::dot(wo, h) * h - wo;
    } else if (uLobe < ps + pc) {
        const glm::vec3 co = toCoat(wo);
        if (co.z <= 0.0f) return s;
        const glm::vec3 h = ggx::sampleVisibleNormal(co, coatAlpha_, u);
        const glm::vec3 ci = 2.0f * glm::dot(co, h) * h - co;
        s.wi = coatTilted_ ? coatFrame_.toWorld(ci) : ci;
    } else if (uLobe < ps + pc + pg) {
        s.wi = glass_.sample(wo, u);
        if (s.wi.z == 0.0f) return s;
    } else {
        s.wi = squareToCosineHemisphere(u);
    }
    // Only the glass lobe may go below: the reflection lobes' samples there are rejections.
    const bool glassLobe = uLobe >= ps + pc && uLobe < ps + pc + pg;
    if (s.wi.z == 0.0f || (s.wi.z < 0.0f && !glassLobe)) return s;
    s.pdf = basePdf(o, wo, s.wi);
    if (!(s.pdf > 0.0f)) return s;
    s.weight = eval(wo, s.wi) * (std::abs(s.wi.z) / s.pdf);
    s.valid = true;
    return s;
}

}  // namespace gabortrace
