#include "shading/bsdf_sheen.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "sampling/sampling.h"

namespace gabortrace::sheen {
namespace {

// Estevez and Kulla's fit of the Charlie distribution's Lambda, interpolated in (1 - alpha)^2
// between its two tabulated roughnesses (the glTF reference BxDF's form).
float lambdaFit(float x, float alpha) {
    const float t = (1.0f - alpha) * (1.0f - alpha);
    const auto mix = [t](float a, float b) { return a + (b - a) * t; };
    const float a = mix(21.5473f, 25.3245f), b = mix(3.82987f, 3.32435f),
                c = mix(0.19823f, 0.16801f), d = mix(-1.97760f, -1.27393f),
                e = mix(-4.32054f, -4.85967f);
    return a / (1.0f + b * std::pow(x, c)) + d * x + e;
}

float lambdaSheen(float cosTheta, float alpha) {
    const float c = std::abs(cosTheta);
    return c < 0.5f ? std::exp(lambdaFit(c, alpha))
                    : std::exp(2.0f * lambdaFit(0.5f, alpha) - lambdaFit(1.0f - c, alpha));
}

constexpr int kSheenMuBins = 32;
constexpr int kSheenRoughBins = 24;
// Roughness below this is its alpha floor (alphaFromRoughness): the table starts there.
constexpr float kMinRoughness = 0.1f;

float tableRoughness(int j) {
    return kMinRoughness + (1.0f - kMinRoughness) * static_cast<float>(j) / (kSheenRoughBins - 1);
}

struct SheenTable {
    std::array<float, kSheenMuBins * kSheenRoughBins> e{};
    SheenTable() {
        for (int j = 0; j < kSheenRoughBins; ++j)
            for (int i = 0; i < kSheenMuBins; ++i)
                e[i * kSheenRoughBins + j] = static_cast<float>(
                    integrateAlbedo((i + 0.5f) / kSheenMuBins, tableRoughness(j), 64, 48));
    }
};

}  // namespace

float alphaFromRoughness(float roughness) {
    const float r = std::clamp(roughness, 0.0f, 1.0f);
    return std::max(r * r, kMinRoughness * kMinRoughness);
}

float charlieNdf(float cosThetaH, float alpha) {
    const float sin2 = std::max(0.0f, 1.0f - cosThetaH * cosThetaH);
    const float invAlpha = 1.0f / alpha;
    return (2.0f + invAlpha) * std::pow(sin2, 0.5f * invAlpha) / (2.0f * kPi);
}

float brdf(const glm::vec3& wo, const glm::vec3& wi, float alpha) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    const glm::vec3 h = glm::normalize(wo + wi);
    const float v = 1.0f / ((1.0f + lambdaSheen(wo.z, alpha) + lambdaSheen(wi.z, alpha)) *
                            (4.0f * wo.z * wi.z));
    return charlieNdf(h.z, alpha) * v;
}

double integrateAlbedo(float cosThetaO, float roughness, int nMu, int nPhi) {
    const float alpha = alphaFromRoughness(roughness);
    const float mu = std::clamp(cosThetaO, 1e-4f, 1.0f);
    const glm::vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
    double sum = 0.0;
    // Midpoint rule in (cos theta_i, phi) over the half of the azimuths the lobe is symmetric in.
    for (int i = 0; i < nMu; ++i) {
        const float c = (i + 0.5f) / nMu;
        const float s = std::sqrt(1.0f - c * c);
        for (int k = 0; k < nPhi; ++k) {
            const float phi = kPi * (k + 0.5f) / nPhi;
            const glm::vec3 wi(s * std::cos(phi), s * std::sin(phi), c);
            sum += brdf(wo, wi, alpha) * c;
        }
    }
    return sum * 2.0 * kPi / (static_cast<double>(nMu) * nPhi);
}

float directionalAlbedo(float cosThetaO, float roughness) {
    static const SheenTable table;
    const float x = std::clamp(cosThetaO * kSheenMuBins - 0.5f, 0.0f, kSheenMuBins - 1.0f);
    const float y = std::clamp((roughness - kMinRoughness) / (1.0f - kMinRoughness), 0.0f, 1.0f) *
                    (kSheenRoughBins - 1);
    const int i0 = std::min(static_cast<int>(x), kSheenMuBins - 2);
    const int j0 = std::min(static_cast<int>(y), kSheenRoughBins - 2);
    const float fx = x - i0, fy = y - j0;
    const auto at = [&](int i, int j) { return table.e[i * kSheenRoughBins + j]; };
    return (1 - fx) * ((1 - fy) * at(i0, j0) + fy * at(i0, j0 + 1)) +
           fx * ((1 - fy) * at(i0 + 1, j0) + fy * at(i0 + 1, j0 + 1));
}

}  // namespace gabortrace::sheen
