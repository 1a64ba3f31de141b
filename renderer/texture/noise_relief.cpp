#include "texture/noise_relief.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "gabor/filter.h"
#include "gabor/gradient.h"
#include "gabor/gradient_statistics.h"

namespace gabortrace {
namespace {

bool finite2(glm::vec2 v) {
    return std::isfinite(v.x) && std::isfinite(v.y);
}

double trace(const glm::dmat2& m) {
    return m[0][0] + m[1][1];
}

// From the unfiltered slope variance and the filtered one's (both traces): what filtering
// removed and what the normal keeps, each finite and >= 0, kept <= total.
void setVariances(double total, double kept, NoiseSlope& out) {
    if (!std::isfinite(total) || !std::isfinite(kept)) return;
    total = std::max(0.0, total);
    kept = std::clamp(kept, 0.0, total);
    out.removedVariance = static_cast<float>(total - kept);
    out.resolvedVariance = static_cast<float>(kept);
}

}  // namespace

NoiseSlope reliefSlope(const NoiseTexture& noise, glm::vec2 uv, const glm::mat2& uvJacobian,
                       TextureFilter filter, float sigmaPixels, bool withVariances) {
    NoiseSlope out;
    const NoiseDefinition& d = noise.definition();
    if (d.space != NoiseSpace::Uv || d.output.kind != NoiseOutput::Kind::Height) return out;
    const glm::vec2 x = noise.noisePoint(uv);
    if (!finite2(x)) return out;
    const glm::mat2 J = noise.noiseJacobian(uvJacobian);
    gabor::ValueGradient2 g;
    if (filter == TextureFilter::None) {
        g = gabor::evaluateWithGradient(noise.noise(), x);
    } else {
        gabor::FilterOptions options;
        options.sigmaPixels = sigmaPixels;
        g = gabor::evaluateFilteredWithGradient(noise.noise(), x, J, options);
    }
    // dH/d(uv) = L^T grad H; over sqrt |det L| it is per noise unit for an isotropic map.
    const glm::mat2 L(glm::vec2(d.uvToNoise[0]), glm::vec2(d.uvToNoise[1]));
    const float metric = 1.0f / std::sqrt(std::abs(glm::determinant(L)));
    const float k = static_cast<float>(d.output.height / noise.sigma());
    out.uv = (k * metric) * (glm::transpose(L) * g.gradient);
    if (!finite2(out.uv)) out.uv = glm::vec2(0.0f);
    if (withVariances) {
        // The slope's covariance is S C S^T with S = k metric L^T; its trace is what alpha^2
        // gains (C the removed part) or what the bumped normal keeps (C the filtered one). For
        // a uv-to-noise map that scales uniformly (L L^T = |det L| I, the usual case) that is
        // k^2 trace(C): the cheap closed form; else the full matrix by quadrature.
        const bool filtered = filter == TextureFilter::Analytic;
        const glm::dmat2 Ld(L);
        const glm::dmat2 LLt = Ld * glm::transpose(Ld);
        const double detL = std::abs(glm::determinant(Ld));
        const bool uniform = std::abs(LLt[0][0] - detL) <= 1e-6 * detL &&
                             std::abs(LLt[1][1] - detL) <= 1e-6 * detL &&
                             std::abs(LLt[1][0]) <= 1e-6 * detL;
        double total = 0.0, kept = 0.0;
        if (uniform) {
            total = static_cast<double>(k) * k * noise.unfilteredGradientTrace();
            kept = filtered ? static_cast<double>(k) * k *
                                  gabor::analyticGradientVarianceTrace(d.params, glm::dmat2(J),
                                                                       sigmaPixels)
                            : total;
        } else {
            const glm::dmat2 S = static_cast<double>(k * metric) * glm::transpose(Ld);
            total = trace(S * noise.unfilteredGradientCovariance() * glm::transpose(S));
            kept = filtered ? trace(S *
                                    gabor::analyticGradientCovariance(d.params, glm::dmat2(J),
                                                                      sigmaPixels) *
                                    glm::transpose(S))
                            : total;
        }
        setVariances(total, kept, out);
    }
    return out;
}

NoiseSlope reliefSlope(const NoiseTexture& noise, const NoiseGeometry& geo, TextureFilter filter,
                       float sigmaPixels, bool withVariances) {
    NoiseSlope out;
    const NoiseDefinition& d = noise.definition();
    if (!isVolumetric(d.space) || d.output.kind != NoiseOutput::Kind::Height) return out;
    const gabor::SurfacePoint s = noise.surfacePoint(geo);
    gabor::FilterOptions options;
    options.sigmaPixels = sigmaPixels;
    const bool filtered = filter == TextureFilter::Analytic && d.space != NoiseSpace::Solid;
    const glm::vec3 dpdx = filtered ? d.scale * geo.dpdx : glm::vec3(0.0f);
    const glm::vec3 dpdy = filtered ? d.scale * geo.dpdy : glm::vec3(0.0f);
    gabor::ValueGradient3 g;
    if (d.space == NoiseSpace::Surface) {
        const gabor::SurfaceNoise& sn = *noise.surfaceNoise();
        g = filtered ? gabor::evaluateFilteredWithGradient(sn, s, dpdx, dpdy, options)
                     : gabor::evaluateWithGradient(sn, s);
    } else {
        // Sliced, and solid (never filtered): the solid noise's tangential gradient at zero
        // footprint.
        g = gabor::evaluateSlicedWithGradient(*noise.solidNoise(), s, dpdx, dpdy, options);
    }
    const float k = static_cast<float>(d.output.height / noise.sigma());
    out.tangent = k * g.gradient;
    if (!(std::isfinite(out.tangent.x) && std::isfinite(out.tangent.y) &&
          std::isfinite(out.tangent.z)))
        out.tangent = glm::vec3(0.0f);
    if (withVariances && d.space == NoiseSpace::Surface) {
        const double total = static_cast<double>(k) * k * noise.unfilteredGradientTrace();
        const double kept = filtered ? static_cast<double>(k) * k *
                                           gabor::analyticSurfaceGradientVarianceTrace(
                                               d.params, glm::dvec3(s.n), glm::dvec3(s.direction),
                                               glm::dvec3(dpdx), glm::dvec3(dpdy), sigmaPixels)
                                     : total;
        setVariances(total, kept, out);
    }
    return out;
}

glm::vec3 bumpedNormal(glm::vec3 n, glm::vec3 slope) {
    const glm::vec3 m = n - slope;
    const float l = glm::length(m);
    if (!(l > 1e-20f) || !std::isfinite(l)) return n;
    return m / l;
}

}  // namespace gabortrace
