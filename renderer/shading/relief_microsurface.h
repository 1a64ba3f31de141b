// Relief bumps shaded as a microsurface (docs/relief.md, "The bumps as a microsurface"): a
// bumped shading normal m at a point stands for a facet of a height field over the smooth
// surface n, which the viewer sees in proportion to its projected area and which its
// neighbours mask and shadow (Smith, for the bumps' Gaussian slopes). Without this weight a
// far, grazing bumpy surface is the mean over area of its facets, each as bright seen edge-on as
// face-on, which no microfacet lobe (and so no roughness transfer) can reproduce.
#pragma once

#include <glm/vec3.hpp>

namespace gabortrace {

class ReliefMicrosurface {
public:
    // wo toward the viewer, n the smooth shading normal and m the bumped one (world, unit, on
    // the viewer's side), slopeVariance the trace of the covariance of the bump slopes that m
    // carries (resolved by the footprint; 0 = no relief: weight 1 everywhere).
    ReliefMicrosurface(const glm::vec3& wo, const glm::vec3& n, const glm::vec3& m,
                       float slopeVariance);

    // False where the facet faces away from the viewer (hidden by the bumps in front of it):
    // the point reflects nothing.
    bool visible() const { return visible_; }
    // The weight of light arriving from (reflection) or leaving through (transmission) wi:
    // projected area (wo.m) / ((wo.n)(m.n)) times the height-correlated Smith term
    // 1 / (1 + Lambda(wo) + Lambda(wi)) (reflection; Lambda(wo) alone through the surface).
    // Its mean over the bumps' area is 1 for wi along n (the area term's mean is 1 / G1(wo)) and
    // below 1 elsewhere (the shadowed share).
    float weight(const glm::vec3& wi) const;

private:
    glm::vec3 n_{0.0f, 0.0f, 1.0f};
    float alpha_ = 0.0f;  // the Beckmann alpha of the slopes: alpha^2 = slopeVariance
    float area_ = 1.0f;   // (wo.m) / ((wo.n)(m.n))
    float lambdaO_ = 0.0f;
    bool visible_ = true;
};

}  // namespace gabortrace
