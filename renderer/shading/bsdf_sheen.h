// KHR_materials_sheen's lobe: the Charlie microfiber distribution (Estevez and Kulla 2017) with
// their fitted visibility, as the specification's reference BxDF defines it, and the directional
// albedo of a white sheen that scales the layers below it.
#pragma once

#include <glm/vec3.hpp>

namespace gabortrace::sheen {

// alpha = roughness^2, roughness kept at 0.1 or more: below, the fitted visibility's albedo at
// grazing angles grows far beyond 1 (1.6 at cos 0.02 already at 0.1).
float alphaFromRoughness(float roughness);
float charlieNdf(float cosThetaH, float alpha);  // D(h), normalised: integral of D cos = 1
// The sheen BRDF of a white sheen, D V, for wo and wi above the surface (unit, shading frame).
float brdf(const glm::vec3& wo, const glm::vec3& wi, float alpha);
// Its directional albedo at cos(theta_o), bilinear in a table over cos(theta_o) and roughness
// that is integrated once, on first use, by a fixed quadrature. It exceeds 1 at grazing angles
// for low roughness (the fit's, and the specification's, model does not conserve energy there).
float directionalAlbedo(float cosThetaO, float roughness);
// The same from scratch, for the table and its test (a midpoint rule over the hemisphere).
double integrateAlbedo(float cosThetaO, float roughness, int nMu, int nPhi);

}  // namespace gabortrace::sheen
