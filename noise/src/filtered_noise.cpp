// Filtered evaluation of Gabor noise: the sparse-convolution sum over the cells that the
// footprint's support ellipse meets, each impulse contributing its filtered kernel.
#include <cmath>

#include <glm/common.hpp>

#include "filtered_noise_internal.h"
#include "gabor/filter.h"
#include "window.h"

namespace gabor {

float filteredCellSumScalar(const FootprintFilter::Coefficients& c, const CellImpulses& imp,
                            float ox, float oy, float r, int& kernels) {
    // ox, oy: the point's offset from the cell's corner, in cell units.
    float sum = 0.0f;
    for (int i = 0; i < imp.count; ++i) {
        const float dx = (ox - imp.u[i]) * r;
        const float dy = (oy - imp.v[i]) * r;
        // The SIMD paths' operation order (Envelope), so that both cut u alike.
        const float u = dx * (c.qxx * dx + 2.0f * c.qxy * dy) + c.qyy * dy * dy;
        if (u >= c.cutRelative) continue;
        const float fx = imp.fx[i], fy = imp.fy[i];
        const float t = u + c.mxx * fx * fx + 2.0f * c.mxy * fx * fy + c.myy * fy * fy;
        if (t >= c.cutAbsolute) continue;
        const float px = c.gxx * fx + c.gxy * fy;
        const float py = c.gxy * fx + c.gyy * fy;
        float window = 1.0f;
        if (c.window > 0.0f) {
            const float m = detail::windowComplement(u * c.window);
            window = m * m;
        }
        sum += imp.weight[i] * std::exp(-t) * window * std::cos(px * dx + py * dy);
        ++kernels;
    }
    return sum;
}

float evaluateFilteredScalar(const GaborNoise& noise, glm::vec2 x, const FootprintFilter& fp,
                             FilterStats* stats) {
    if (stats) *stats = FilterStats{0, 0, 0, fp.mode()};
    if (!usablePoint(x, noise.radius()) || fp.mode() == FootprintFilter::Mode::Mean) return 0.0f;
    if (fp.mode() == FootprintFilter::Mode::Unfiltered) return noise.evaluate(x);
    int cells = 0, impulses = 0, kernels = 0;
    CellImpulses imp;
    const float sum = forEachSupportCell(noise, x, fp, [&](glm::ivec2 cell, float ox, float oy) {
        noise.cellImpulses(cell, imp);
        ++cells;
        impulses += imp.count;
        return filteredCellSumScalar(fp.coefficients(), imp, ox, oy, noise.radius(), kernels);
    });
    if (stats) {
        stats->route = FilterStats::Route::ScalarWalk;
        stats->cells = cells;
        stats->impulses = impulses;
        stats->kernels = kernels;
    }
    return fp.coefficients().amplitude * sum;
}

float evaluateFiltered(const GaborNoise& noise, glm::vec2 x, const glm::mat2& J,
                       const FilterOptions& options) {
    return evaluateFiltered(noise, x, FootprintFilter(noise, glm::dmat2(J), options));
}

float evaluateFiltered(const GaborNoise& noise, glm::vec2 x, const glm::mat2& J,
                       float sigmaPixels) {
    FilterOptions options;
    options.sigmaPixels = sigmaPixels;
    return evaluateFiltered(noise, x, J, options);
}

}  // namespace gabor
