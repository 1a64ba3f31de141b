// Scalar references of the 2D noise's value and gradient in one pass, unfiltered and filtered:
// the same walks, cuts and operation order as evaluateScalar and evaluateFilteredScalar, with
// each kept kernel's derivative added beside its value.
#include <cmath>
#include <numbers>

#include <glm/common.hpp>

#include "filtered_noise_internal.h"
#include "gabor/gradient.h"
#include "window.h"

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
    const bool smooth = detail::smoothWindow(p);
    const float invR2 = 1.0f / r2;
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
                // The envelope's radial factor e'/(e |d|) and the window W: with the smooth
                // window W = m^2, m = 1 - d^2/r^2, grad(e W) = e d (-2 pi a^2 m^2 - 4 m / r^2).
                float radial = -2.0f * piA2, window = 1.0f;
                if (smooth) {
                    const float m = detail::windowComplement(d2 * invR2);
                    window = m * m;
                    radial = m * (m * radial - 4.0f * invR2);
                }
                sum += we * window * c;
                gx += we * (radial * dx * c - window * twoPi * fx * s);
                gy += we * (radial * dy * c - window * twoPi * fy * s);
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
        // grad u = 2 pi Q d; the smooth window W(u / ln 20) = m^2 adds -4 m / ln 20 pi Q d.
        float radial = -2.0f, window = 1.0f;
        if (c.window > 0.0f) {
            const float m = detail::windowComplement(u * c.window);
            window = m * m;
            radial = -2.0f * m * (m + 2.0f * c.window);
        }
        sum += we * window * cs;
        gx += we * (radial * (c.qxx * dx + c.qxy * dy) * cs - window * px * sn);
        gy += we * (radial * (c.qxy * dx + c.qyy * dy) * cs - window * py * sn);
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
