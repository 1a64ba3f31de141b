// The Beckmann microfacet distribution (Gaussian slopes), for the share of a specular lobe that
// stands for Gabor relief filtered away (docs/relief.md, "Roughness transfer"): a sum of many
// Gabor kernels has Gaussian slopes, whose distribution GGX's long tails do not fit.
// Directions are in the shading frame (+z the normal).
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace gabortrace::beckmann {

// D(h) = exp(-tan^2 / alpha^2) / (pi alpha^2 cos^4): slopes Gaussian with variance alpha^2 / 2
// per axis, so alpha^2 is the slopes' covariance trace.
float ndf(float cosThetaH, float alpha);
// Smith's Lambda of that slope distribution (exact for Gaussian slopes).
float lambda(float cosTheta, float alpha);
// h distributed as D(h) cos(theta_h) (the area-weighted normals).
glm::vec3 sampleNormal(float alpha, glm::vec2 u);
// The density of wi = reflect(-wo, h) for h from sampleNormal: D(h) h.z / (4 wo.h).
float reflectionPdf(const glm::vec3& wo, const glm::vec3& wi, float alpha);

}  // namespace gabortrace::beckmann
