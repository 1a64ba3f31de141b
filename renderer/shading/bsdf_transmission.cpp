#include "shading/bsdf_transmission.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "sampling/sampling.h"
#include "shading/bsdf.h"
#include "shading/thin_film.h"

namespace gabortrace {

float dielectricFresnel(float cosThetaI, float eta) {
    const float c = std::clamp(cosThetaI, 0.0f, 1.0f);
    const float sin2T = (1.0f - c * c) / (eta * eta);
    if (sin2T >= 1.0f) return 1.0f;
    const float cosT = std::sqrt(1.0f - sin2T);
    const float parallel = (eta * c - cosT) / (eta * c + cosT);
    const float perpendicular = (c - eta * cosT) / (c + eta * cosT);
    return 0.5f * (parallel * parallel + perpendicular * perpendicular);
}

namespace {

glm::vec3 mirrorZ(const glm::vec3& w) {
    return {w.x, w.y, -w.z};
}

// D(h) G2 / (4 |wo.z| |wi.z|) of the GGX reflection lobe for wo and wi above the surface.
float microfacetReflection(const glm::vec3& wo, const glm::vec3& wi, const glm::vec3& h,
                           float alpha) {
    const float g2 = 1.0f / (1.0f + ggx::lambda(wo.z, alpha) + ggx::lambda(wi.z, alpha));
    return ggx::ndf(h.z, alpha) * g2 / (4.0f * wo.z * wi.z);
}

// The generalised half vector of refraction (Walter et al. 2007, eq. 16), on the +z side; zero
// where wo and wi do not lie on the front of one microfacet.
glm::vec3 refractionHalfVector(const glm::vec3& wo, const glm::vec3& wi, float eta) {
    glm::vec3 h = wo + eta * wi;
    const float len = glm::length(h);
    if (!(len > 1e-7f)) return glm::vec3(0.0f);
    h /= len;
    if (h.z < 0.0f) h = -h;
    if (glm::dot(h, wo) <= 0.0f || glm::dot(h, wi) >= 0.0f) return glm::vec3(0.0f);
    return h;
}

}  // namespace

GlassLobe::GlassLobe(const GlassInputs& in)
    : in_(in), alpha_(ggx::alphaFromRoughness(in.roughness)) {
    in_.roughness = std::clamp(in.roughness, 0.0f, 1.0f);
    in_.specularWeight = std::clamp(in.specularWeight, 0.0f, 1.0f);
    in_.f0 = std::clamp(in.f0, 0.0f, 1.0f);
    in_.tint = glm::clamp(in.tint, glm::vec3(0.0f), glm::vec3(1.0f));
    // Schlick's Fresnel averages to f0 + (1 - f0) / 21 over the cosine-weighted hemisphere.
    avgReflectance_ = in_.specularWeight * (in_.f0 + (1.0f - in_.f0) / 21.0f);
    metalAvg_ = in_.thin ? ggx::averageAlbedo(in_.roughness, 1.0f) : 0.0f;
    // The film lies on the file's front: a volume sees it from outside only (eta above 1); from
    // inside, the glass meets the film from below, which the extension's model does not cover.
    in_.iridescence = std::clamp(in.iridescence, 0.0f, 1.0f);
    film_ = in_.iridescence > 0.0f && in.filmThickness > 0.0f && (in_.thin || in_.eta > 1.0f);
}

glm::vec3 GlassLobe::reflectanceRgb(float cosTheta) const {
    const float c = std::clamp(cosTheta, 0.0f, 1.0f);
    const float plain =
        in_.thin ? in_.specularWeight * (in_.f0 + (1.0f - in_.f0) * std::pow(1.0f - c, 5.0f))
                 : in_.specularWeight * dielectricFresnel(cosTheta, in_.eta);
    if (!film_) return glm::vec3(plain);
    return glm::mix(glm::vec3(plain),
                    thinfilm::fresnel(c, in_.filmIor, in_.filmThickness, in_.filmF0),
                    in_.iridescence);
}

float GlassLobe::reflectance(float cosTheta) const {
    const glm::vec3 r = reflectanceRgb(cosTheta);
    return std::max({r.r, r.g, r.b});
}

float GlassLobe::reflectProbability(float cosThetaO) const {
    if (in_.specularWeight <= 0.0f) return 0.0f;
    // Both branches stay reachable: the microfacets' Fresnel differs from the macro-surface's.
    return std::clamp(reflectance(cosThetaO), 0.02f, 0.98f);
}

float GlassLobe::msReflect(float muO, float muI) const {
    // Kulla-Conty for the thin sheet: reflection and transmission share one white GGX lobe (the
    // transmitted half mirrored), whose lost energy 1 - E(mu_o) comes back as this lobe over
    // both sides, split by the mean reflectance (reciprocal; the total is exactly 1).
    const float eo = ggx::directionalAlbedo(muO, in_.roughness, 1.0f);
    const float ei = ggx::directionalAlbedo(muI, in_.roughness, 1.0f);
    return std::max(0.0f, 1.0f - eo) * std::max(0.0f, 1.0f - ei) /
           (kPi * std::max(1.0f - metalAvg_, 1e-6f));
}

glm::vec3 GlassLobe::eval(const glm::vec3& wo, const glm::vec3& wi) const {
    if (wo.z <= 0.0f || wi.z == 0.0f) return glm::vec3(0.0f);
    if (in_.thin) {
        const bool reflect = wi.z > 0.0f;
        const glm::vec3 wr = reflect ? wi : mirrorZ(wi);
        const glm::vec3 h = glm::normalize(wo + wr);
        const glm::vec3 r = reflectanceRgb(glm::dot(wo, h));
        const float single = microfacetReflection(wo, wr, h, alpha_);
        const float ms = msReflect(wo.z, wr.z);
        if (reflect) return r * single + glm::vec3(avgReflectance_ * ms);
        const float t = 1.0f - std::max({r.r, r.g, r.b});
        return in_.tint * (t * single + (1.0f - avgReflectance_) * ms);
    }
    if (wi.z > 0.0f) {
        const glm::vec3 h = glm::normalize(wo + wi);
        return reflectanceRgb(glm::dot(wo, h)) * microfacetReflection(wo, wi, h, alpha_);
    }
    const float eta = in_.eta;
    const glm::vec3 h = refractionHalfVector(wo, wi, eta);
    if (h == glm::vec3(0.0f)) return glm::vec3(0.0f);
    const float oh = glm::dot(wo, h), ih = glm::dot(wi, h);
    const float g2 = 1.0f / (1.0f + ggx::lambda(wo.z, alpha_) + ggx::lambda(wi.z, alpha_));
    const float denom = eta * ih + oh;
    // Walter's f_t with eta^2 (ih oh) / (wo.z wi.z (eta ih + oh)^2), then 1 / eta^2 for radiance.
    const float ft = ggx::ndf(h.z, alpha_) * g2 * (1.0f - reflectance(oh)) *
                     std::abs(ih * oh / (wo.z * wi.z * denom * denom));
    return in_.tint * ft;
}

float GlassLobe::pdf(const glm::vec3& wo, const glm::vec3& wi) const {
    if (wo.z <= 0.0f || wi.z == 0.0f) return 0.0f;
    const float pr = reflectProbability(wo.z);
    if (wi.z > 0.0f) return pr * ggx::reflectionPdf(wo, wi, alpha_);
    if (in_.thin) return (1.0f - pr) * ggx::reflectionPdf(wo, mirrorZ(wi), alpha_);
    const float eta = in_.eta;
    const glm::vec3 h = refractionHalfVector(wo, wi, eta);
    if (h == glm::vec3(0.0f)) return 0.0f;
    const float oh = glm::dot(wo, h), ih = glm::dot(wi, h);
    // Visible normals D_wo(h) = G1(wo) D(h) (wo.h) / wo.z, times dh/dwi = eta^2 |wi.h| /
    // (eta wi.h + wo.h)^2.
    const float visible = ggx::ndf(h.z, alpha_) * oh / (wo.z * (1.0f + ggx::lambda(wo.z, alpha_)));
    const float denom = eta * ih + oh;
    return (1.0f - pr) * visible * eta * eta * std::abs(ih) / (denom * denom);
}

glm::vec3 GlassLobe::sample(const glm::vec3& wo, glm::vec2 u) const {
    if (wo.z <= 0.0f) return glm::vec3(0.0f);
    const float pr = reflectProbability(wo.z);
    const bool reflect = u.x < pr;
    u.x = reflect ? u.x / pr : (u.x - pr) / (1.0f - pr);
    u.x = std::min(u.x, 0x1.fffffep-1f);
    const glm::vec3 h = ggx::sampleVisibleNormal(wo, alpha_, u);
    const float oh = glm::dot(wo, h);
    if (reflect || in_.thin) {
        const glm::vec3 wr = 2.0f * oh * h - wo;
        if (wr.z <= 0.0f) return glm::vec3(0.0f);
        return reflect ? wr : mirrorZ(wr);
    }
    // Snell at the microfacet: wi = -wo / eta + (cos_i / eta - cos_t) h.
    const float eta = in_.eta;
    const float sin2T = (1.0f - oh * oh) / (eta * eta);
    if (sin2T >= 1.0f) return glm::vec3(0.0f);
    const float cosT = std::sqrt(1.0f - sin2T);
    const glm::vec3 wi = glm::normalize(-wo / eta + (oh / eta - cosT) * h);
    return wi.z < 0.0f ? wi : glm::vec3(0.0f);
}

float GlassLobe::energyEstimate(const glm::vec3& wo) const {
    const float r = reflectance(wo.z);
    return r + (1.0f - r) * luminance(in_.tint);
}

}  // namespace gabortrace
