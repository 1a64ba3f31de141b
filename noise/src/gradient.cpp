// Scalar references of the 2D noise's value and gradient in one pass, unfiltered and filtered:
// the same walks, cuts and operation order as evaluateScalar and evaluateFilteredScalar, with
// each kept kernel's derivative added beside its value.
#include <cmath>
#include <numbers>

#include <glm/common.hpp>

#include "filtered_noise_internal.h"
#include "gabor/gradient.h"

namespace gabor {

ValueGradient2 evaluateWithGradientScalar(const GaborNoise& noise, glm::vec2 x) {
    if (!usablePoint(x, noise.radius())) return {};
    const GaborParams& p = noise.params();
    const float r = noise.radius();
    const glm::vec2 xc = x / r;
    const glm::vec2 base = glm::floor(xc);
    const glm::vec2 frac = xc - base;
    const glm::ivec2 cell(base);
    const float r2 = r * r;
    const float piA2 = std::numbers::pi_v<float> * static_cast<float>(p.a * p.a);
    const float twoPi = 2.0f * std::numbers::pi_v<float>;
    CellImpulses impulses;
    float sum = 0.0f, gx = 0.0f, gy = 0.0f;
    for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
            noise.cellImpulses(cell + glm::ivec2(di, dj), impulses);
            for (int i = 0; i < impulses.count; ++i) {
                const float dx = (frac.x - static_cast<float>(di) - impulses.u[i]) * r;
                const float dy = (frac.y - static_cast<float>(dj) - impulses.v[i]) * r;
                const float d2 = dx * dx + dy * dy;
                if (d2 >= r2) continue;  // the value's cut, so the same kernels
                const float fx = impulses.fx[i], fy = impulses.fy[i];
                const float we = impulses.weight[i] * std::exp(-piA2 * d2);
                const float phase = twoPi * (fx * dx + fy * dy);
                const float c = std::cos(phase), s = std::sin(phase);
                sum += we * c;
                gx += we * (-2.0f * piA2 * dx * c - twoPi * fx * s);
                gy += we * (-2.0f * piA2 * dy * c - twoPi * fy * s);
            }
        }
    }
    const auto K = static_cast<float>(p.K);
    return {K * sum, K * glm::vec2(gx, gy)};
}

namespace {

// filteredCellSumScalar with the gradient: u = pi d^T Q d has gradient 2 pi Q d, the phase
// (G F) . d has gradient G F.
void filteredCellGradientScalar(const FootprintFilter::Coefficients& c, const CellImpulses& imp,
                                float ox, float oy, float r, float& sum, float& gx, float& gy) {
    for (int i = 0; i < imp.count; ++i) {
        const float dx = (ox - imp.u[i]) * r;
        const float dy = (oy - imp.v[i]) * r;
        const float u = c.qxx * dx * dx + 2.0f * c.qxy * dx * dy + c.qyy * dy * dy;
        if (u >= c.cutRelative) continue;
        const float fx = imp.fx[i], fy = imp.fy[i];
        const float t = u + c.mxx * fx * fx + 2.0f * c.mxy * fx * fy + c.myy * fy * fy;
        if (t >= c.cutAbsolute) continue;
        const float px = c.gxx * fx + c.gxy * fy;
        const float py = c.gxy * fx + c.gyy * fy;
        const float phase = px * dx + py * dy;
        const float we = imp.weight[i] * std::exp(-t);
        const float cs = std::cos(phase), sn = std::sin(phase);
        sum += we * cs;
        gx += we * (-2.0f * (c.qxx * dx + c.qxy * dy) * cs - px * sn);
        gy += we * (-2.0f * (c.qxy * dx + c.qyy * dy) * cs - py * sn);
    }
}

}  // namespace

ValueGradient2 evaluateFilteredWithGradientScalar(const GaborNoise& noise, glm::vec2 x,
                                                  const FootprintFilter& fp) {
    if (!usablePoint(x, noise.radius()) || fp.mode() == FootprintFilter::Mode::Mean) return {};
    if (fp.mode() == FootprintFilter::Mode::Unfiltered) return evaluateWithGradientScalar(noise, x);
    CellImpulses imp;
    float sum = 0.0f, gx = 0.0f, gy = 0.0f;
    forEachSupportCell(noise, x, fp, [&](glm::ivec2 cell, float ox, float oy) {
        noise.cellImpulses(cell, imp);
        filteredCellGradientScalar(fp.coefficients(), imp, ox, oy, noise.radius(), sum, gx, gy);
        return 0.0f;
    });
    const float A = fp.coefficients().amplitude;
    return {A * sum, A * glm::vec2(gx, gy)};
}

ValueGradient2 evaluateFilteredWithGradient(const GaborNoise& noise, glm::vec2 x,
                                            const glm::mat2& J, const FilterOptions& options) {
    return evaluateFilteredWithGradient(noise, x, FootprintFilter(noise, glm::dmat2(J), options));
}

}  // namespace gabor
