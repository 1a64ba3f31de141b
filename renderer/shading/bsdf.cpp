#include "shading/bsdf.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "sampling/sampling.h"
#include "shading/ggx_tables.h"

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
    // Stretch the view direction to the hemisphere configuration, sample the projected
    // disk (warped toward the visible half), and unstretch.
    const glm::vec3 vh = glm::normalize(glm::vec3(alpha * wo.x, alpha * wo.y, wo.z));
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
    return glm::normalize(glm::vec3(alpha * nh.x, alpha * nh.y, std::max(1e-7f, nh.z)));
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
constexpr float kDielectricF0 = 0.04f;
}

GltfBsdf::GltfBsdf(const glm::vec3& baseColor, float metallic, float roughness,
                   float specularWeight)
    : baseColor_(glm::clamp(baseColor, glm::vec3(0.0f), glm::vec3(1.0f))),
      metallic_(std::clamp(metallic, 0.0f, 1.0f)),
      roughness_(std::clamp(roughness, 0.0f, 1.0f)),
      alpha_(ggx::alphaFromRoughness(roughness)),
      specularWeight_(std::clamp(specularWeight, 0.0f, 1.0f)) {
    dielectricAvg_ = specularWeight_ * ggx::averageAlbedo(roughness_, kDielectricF0);
    metalAvg_ = ggx::averageAlbedo(roughness_, 1.0f);
    // Kulla-Conty: the multiply-scattered energy of a tinted conductor is scaled by
    // F_ms = F_avg^2 E_avg / (1 - F_avg (1 - E_avg)), with F_avg = f0 + (1 - f0) / 21 for
    // Schlick's Fresnel.
    const glm::vec3 fAvg = baseColor_ + (glm::vec3(1.0f) - baseColor_) / 21.0f;
    const glm::vec3 fMs = fAvg * fAvg * metalAvg_ / (glm::vec3(1.0f) - fAvg * (1.0f - metalAvg_));
    metalMsScale_ = fMs / (kPi * std::max(1.0f - metalAvg_, 1e-6f));
}

glm::vec3 GltfBsdf::eval(const glm::vec3& wo, const glm::vec3& wi) const {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return glm::vec3(0.0f);
    const glm::vec3 h = glm::normalize(wo + wi);
    const float voh = std::max(0.0f, glm::dot(wo, h));
    const float g2 = 1.0f / (1.0f + ggx::lambda(wo.z, alpha_) + ggx::lambda(wi.z, alpha_));
    const float microfacet = ggx::ndf(h.z, alpha_) * g2 / (4.0f * wo.z * wi.z);
    const float c5 = std::pow(1.0f - voh, 5.0f);

    glm::vec3 f(0.0f);
    const ggx::AlbedoTerms albedoIn = ggx::albedoTerms(ggx::shippedTables(), wi.z, roughness_);
    if (metallic_ < 1.0f) {
        const float spec =
            specularWeight_ * (kDielectricF0 + (1.0f - kDielectricF0) * c5) * microfacet;
        const float eo = outgoing(wo.z).dielectric;
        const float ei = specularWeight_ * albedoIn.at(kDielectricF0);
        const float base = std::max(0.0f, 1.0f - eo) * std::max(0.0f, 1.0f - ei) /
                           std::max(1.0f - dielectricAvg_, 1e-6f);
        f += (1.0f - metallic_) * (glm::vec3(spec) + baseColor_ * (kInvPi * base));
    }
    if (metallic_ > 0.0f) {
        const glm::vec3 fresnel = baseColor_ + (glm::vec3(1.0f) - baseColor_) * c5;
        const float eo = outgoing(wo.z).metal;
        const float ei = albedoIn.at(1.0f);
        const float ms = std::max(0.0f, 1.0f - eo) * std::max(0.0f, 1.0f - ei);
        f += metallic_ * (fresnel * microfacet + metalMsScale_ * ms);
    }
    return f;
}

const GltfBsdf::OutgoingTerms& GltfBsdf::outgoing(float cosThetaO) const {
    if (outgoing_.cosTheta == cosThetaO) return outgoing_;
    OutgoingTerms& o = outgoing_;
    o.cosTheta = cosThetaO;
    const ggx::AlbedoTerms albedo = ggx::albedoTerms(ggx::shippedTables(), cosThetaO, roughness_);
    o.dielectric = specularWeight_ * albedo.at(kDielectricF0);
    o.metal = albedo.at(1.0f);
    // Energy of the specular lobes (dielectric layer, metal with its multiple scattering) and
    // of the diffuse base; each specular lobe sends visibleNormalShare of its energy to the
    // visible normals and the rest, with the base, to the cosine lobe.
    float spec = (1.0f - metallic_) * o.dielectric *
                 ggx::visibleNormalShare(cosThetaO, roughness_, /*metal=*/false);
    float total = spec + (1.0f - metallic_) * (1.0f - o.dielectric) * luminance(baseColor_);
    if (metallic_ > 0.0f) {
        const glm::vec3 metalSs(albedo.at(baseColor_.r), albedo.at(baseColor_.g),
                                albedo.at(baseColor_.b));
        const float metal = luminance(metalSs) + luminance(metalMsScale_) * kPi * (1.0f - o.metal) *
                                                     std::max(1.0f - metalAvg_, 1e-6f);
        spec += metallic_ * metal * ggx::visibleNormalShare(cosThetaO, roughness_, /*metal=*/true);
        total += metallic_ * metal;
    }
    if (!(total > 0.0f)) {
        o.specularProbability = 0.5f;
    } else if (spec <= 0.0f) {
        o.specularProbability = 0.0f;  // every sample from the cosine lobe
    } else {
        // At least 2% to the visible normals wherever a specular lobe wants any: a mostly
        // diffuse material's highlight must not rest on the cosine lobe's density alone.
        o.specularProbability = std::clamp(spec / total, 0.02f, 1.0f);
    }
    return o;
}

BsdfSample GltfBsdf::sample(const glm::vec3& wo, glm::vec2 u) const {
    if (wo.z <= 0.0f) return {};
    const float ps = outgoing(wo.z).specularProbability;
    const bool specular = u.x < ps;
    u.x = specular ? u.x / ps : (u.x - ps) / (1.0f - ps);
    u.x = std::min(u.x, 0x1.fffffep-1f);  // rounding must not reach 1
    return sample(wo, specular ? 0.0f : 1.0f, u);
}

float GltfBsdf::pdf(const glm::vec3& wo, const glm::vec3& wi) const {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    const float ps = outgoing(wo.z).specularProbability;
    return ps * ggx::reflectionPdf(wo, wi, alpha_) + (1.0f - ps) * cosineHemispherePdf(wi.z);
}

BsdfSample GltfBsdf::sample(const glm::vec3& wo, float uLobe, glm::vec2 u) const {
    BsdfSample s;
    if (wo.z <= 0.0f) return s;
    const float ps = outgoing(wo.z).specularProbability;
    if (uLobe < ps) {
        const glm::vec3 h = ggx::sampleVisibleNormal(wo, alpha_, u);
        s.wi = 2.0f * glm::dot(wo, h) * h - wo;
    } else {
        s.wi = squareToCosineHemisphere(u);
    }
    if (s.wi.z <= 0.0f) return s;
    s.pdf = ps * ggx::reflectionPdf(wo, s.wi, alpha_) + (1.0f - ps) * cosineHemispherePdf(s.wi.z);
    if (!(s.pdf > 0.0f)) return s;
    s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    s.valid = true;
    return s;
}

}  // namespace gabortrace
