#include "shading/beckmann.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "sampling/sampling.h"

namespace gabortrace::beckmann {

float ndf(float cosThetaH, float alpha) {
    if (cosThetaH <= 0.0f) return 0.0f;
    const float c2 = cosThetaH * cosThetaH;
    const float tan2 = (1.0f - c2) / c2;
    const float a2 = alpha * alpha;
    return std::exp(-tan2 / a2) / (kPi * a2 * c2 * c2);
}

float lambda(float cosTheta, float alpha) {
    const float c2 = cosTheta * cosTheta;
    if (c2 >= 1.0f) return 0.0f;
    if (cosTheta <= 0.0f) return 1e30f;
    // a = cot(theta) / alpha; Lambda = (erf(a) - 1) / 2 + exp(-a^2) / (2 a sqrt(pi)).
    const float a = cosTheta / (alpha * std::sqrt(1.0f - c2));
    if (a > 6.0f) return 0.0f;  // erf(6) is 1 in float, the exponential below 1e-16
    return 0.5f * (std::erf(a) - 1.0f) + std::exp(-a * a) / (2.0f * a * std::sqrt(kPi));
}

glm::vec3 sampleNormal(float alpha, glm::vec2 u) {
    // tan^2(theta) = -alpha^2 ln(1 - u): the Gaussian slope's squared length, exponential.
    const float tan2 = -alpha * alpha * std::log1p(-std::min(u.x, 0x1.fffffep-1f));
    const float cosTheta = 1.0f / std::sqrt(1.0f + tan2);
    const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
    const float phi = 2.0f * kPi * u.y;
    return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

float reflectionPdf(const glm::vec3& wo, const glm::vec3& wi, float alpha) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    const glm::vec3 h = glm::normalize(wo + wi);
    const float voh = glm::dot(wo, h);
    if (!(voh > 0.0f)) return 0.0f;
    return ndf(h.z, alpha) * h.z / (4.0f * voh);
}

}  // namespace gabortrace::beckmann
