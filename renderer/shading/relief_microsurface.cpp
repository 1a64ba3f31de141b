#include "shading/relief_microsurface.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "shading/beckmann.h"

namespace gabortrace {

ReliefMicrosurface::ReliefMicrosurface(const glm::vec3& wo, const glm::vec3& n, const glm::vec3& m,
                                       float slopeVariance)
    : n_(n) {
    if (!(slopeVariance > 0.0f) || !std::isfinite(slopeVariance)) return;
    const float on = glm::dot(wo, n), om = glm::dot(wo, m), mn = glm::dot(m, n);
    if (!(on > 0.0f && om > 0.0f && mn > 0.0f)) {
        visible_ = false;
        return;
    }
    alpha_ = std::sqrt(slopeVariance);
    area_ = om / (on * mn);
    lambdaO_ = beckmann::lambda(on, alpha_);
}

float ReliefMicrosurface::weight(const glm::vec3& wi) const {
    if (!visible_) return 0.0f;
    if (alpha_ <= 0.0f) return 1.0f;
    const float in = glm::dot(wi, n_);
    // Through the surface the bumps only mask (the far side's shadowing is the glass's own).
    const float lambdaI = in > 0.0f ? beckmann::lambda(in, alpha_) : 0.0f;
    const float w = area_ / (1.0f + lambdaO_ + lambdaI);
    return std::isfinite(w) ? w : 0.0f;
}

}  // namespace gabortrace
