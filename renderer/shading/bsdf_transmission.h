// The glass lobe of KHR_materials_transmission: a rough dielectric interface (GGX microfacet
// reflection and refraction, Walter et al. 2007) where the material has a volume
// (KHR_materials_volume), or a thin-walled sheet, which refracts in and straight back out, where
// it has none. GltfBsdf (bsdf.h) mixes it with the opaque dielectric by the transmission weight.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace gabortrace {

// Unpolarised Fresnel reflectance of a smooth dielectric interface for light arriving at
// cosine cosThetaI (> 0) to the normal on its side; eta = n_beyond / n_arriving. 1 at total
// internal reflection.
float dielectricFresnel(float cosThetaI, float eta);

struct GlassInputs {
    float roughness = 0.0f;
    // n on the far side (where refracted light goes) over n on wo's side: the material's ior
    // entering, its inverse leaving. Unused when thin.
    float eta = 1.5f;
    bool thin = true;
    glm::vec3 tint{1.0f};  // what the transmitted light is multiplied by (the base colour)
    // KHR_materials_specular: scales the reflectance (f0 and f90 alike); what it does not
    // reflect is transmitted. f0 is the thin sheet's Schlick f0 (the volume uses eta's exact
    // Fresnel, which has total internal reflection).
    float specularWeight = 1.0f;
    float f0 = 0.04f;
    // KHR_materials_iridescence: a film (weight, index, thickness in nm, and the f0 it sees under
    // it) mixed into the reflectance of light arriving from the front (a thin sheet's either
    // side; a volume's outside); what is not reflected is transmitted as 1 - the strongest
    // channel, as the extension's rgb_mix weighs the layer below.
    float iridescence = 0.0f;
    float filmIor = 1.3f, filmThickness = 0.0f;
    glm::vec3 filmF0{0.04f};
};

// Directions in the shading frame, wo.z > 0; wi.z < 0 is transmission. Values are for radiance
// transport: refraction carries the 1 / eta^2 of radiance changing medium.
class GlassLobe {
public:
    explicit GlassLobe(const GlassInputs& in);

    glm::vec3 eval(const glm::vec3& wo, const glm::vec3& wi) const;  // f, without the cosine
    float pdf(const glm::vec3& wo, const glm::vec3& wi) const;
    // u.x chooses reflection or transmission (by the macro-surface's Fresnel at wo) and is
    // rescaled for the microfacet sample. Returns the direction (zero when the sample is
    // rejected: below the horizon, or total internal reflection at the microfacet).
    glm::vec3 sample(const glm::vec3& wo, glm::vec2 u) const;
    // The albedo of the lobe at wo, roughly (for the lobe choice): reflectance plus the tinted
    // rest.
    float energyEstimate(const glm::vec3& wo) const;

    bool thin() const { return in_.thin; }
    float eta() const { return in_.eta; }

private:
    float reflectance(float cosTheta) const;          // specular weight x Fresnel (strongest)
    glm::vec3 reflectanceRgb(float cosTheta) const;   // per channel, with the film's
    float reflectProbability(float cosThetaO) const;  // of choosing reflection at wo
    float msReflect(float muO, float muI) const;      // the thin sheet's compensation lobe

    GlassInputs in_;
    float alpha_;
    float avgReflectance_;  // thin: the Schlick Fresnel's cosine-weighted mean, times specular
    float metalAvg_;        // thin: E_avg of the white single-scattering lobe
    bool film_;             // a film on the side light arrives from
};

}  // namespace gabortrace
