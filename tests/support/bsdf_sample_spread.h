// Test helpers for BSDF sampling: how much the sampled weights f cos / pdf scatter (the measure
// of a sampling strategy's variance that the lobe-choice tests compare), and the fraction of
// samples that are valid (what a pdf with rejected directions integrates to).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "sampling/sampler.h"
#include "sampling/sampling.h"
#include "shading/bsdf.h"

namespace gabortrace::test {

// Relative standard deviation of the luminance of f cos / pdf over n independent samples;
// `sample` maps a 2D number to a BsdfSample.
template <typename Sample>
double relativeSpread(Sample&& sample, int n) {
    double m = 0.0, m2 = 0.0;
    for (int s = 0; s < n; ++s) {
        PixelSampler rng(5, 8, static_cast<std::uint32_t>(s), 21);
        const BsdfSample bs = sample(rng.next2D());
        const double w = bs.valid ? luminance(bs.weight) : 0.0;
        m += w;
        m2 += w * w;
    }
    m /= n;
    m2 /= n;
    return std::sqrt(std::max(0.0, m2 - m * m)) / m;
}

// A fixed two-lobe mixture to compare a BSDF's own lobe choice with: GGX visible normals of
// `alpha` with probability q, the cosine lobe otherwise, weighted by the BSDF's eval and the
// mixture's pdf.
template <typename Bsdf>
BsdfSample sampleFixedMixture(const Bsdf& bsdf, const glm::vec3& wo, float alpha, float q,
                              glm::vec2 u) {
    BsdfSample bs;
    const bool specular = u.x < q;
    u.x = specular ? u.x / q : (u.x - q) / (1.0f - q);
    u.x = std::min(u.x, 0x1.fffffep-1f);
    if (specular) {
        const glm::vec3 h = ggx::sampleVisibleNormal(wo, alpha, u);
        bs.wi = 2.0f * glm::dot(wo, h) * h - wo;
    } else {
        bs.wi = squareToCosineHemisphere(u);
    }
    if (bs.wi.z <= 0.0f) return bs;
    bs.pdf = q * ggx::reflectionPdf(wo, bs.wi, alpha) + (1.0f - q) * cosineHemispherePdf(bs.wi.z);
    bs.weight = bsdf.eval(wo, bs.wi) * (bs.wi.z / bs.pdf);
    bs.valid = bs.pdf > 0.0f;
    return bs;
}

// Fraction of n samples that are valid; `sample` draws one BsdfSample from the PixelSampler it
// is given (one per sample index, seeded as the pdf-integral tests always were).
template <typename Sample>
double validSampleFraction(Sample&& sample, int n) {
    int valid = 0;
    for (int s = 0; s < n; ++s) {
        PixelSampler rng(9, 9, static_cast<std::uint32_t>(s), 3);
        if (sample(rng).valid) ++valid;
    }
    return static_cast<double>(valid) / n;
}

}  // namespace gabortrace::test
