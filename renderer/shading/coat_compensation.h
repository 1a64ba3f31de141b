// What a clear coat's reciprocal attenuation of the specular lobes below it, 1 - max(E_c(wo),
// E_c(wi)), takes from a white metal beyond the coat's own albedo: L(wo) = integral of
// f_metal cos max(0, E_c(wi) - E_c(wo)), per unit coat weight. GltfBsdf returns it with the
// reciprocal lobe L(wo) L(wi) / (pi mean(L)), so a coat over white metal keeps its energy.
#pragma once

namespace gabortrace::coat {

// L at cos(theta_o) for a white metal of `baseRoughness` under a coat of `coatRoughness` and
// weight 1 (L is linear in the weight), trilinear in a table integrated once, on first use.
float metalLoss(float cosThetaO, float baseRoughness, float coatRoughness);
// Its cosine-weighted mean, the integral of L(mu) 2 mu dmu.
float metalLossAverage(float baseRoughness, float coatRoughness);
// L from scratch by `n` samples of the metal's own lobe (the table's entries, and its test).
double integrateMetalLoss(float cosThetaO, float baseRoughness, float coatRoughness, int n);

}  // namespace gabortrace::coat
