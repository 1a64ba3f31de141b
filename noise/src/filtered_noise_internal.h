// Shared by the scalar and SIMD filtered evaluators: the walk over the cells that the
// footprint's support ellipse meets, row by row, so a long thin footprint visits a thin band of
// cells rather than its whole bounding box.
#pragma once

#include <cmath>

#include <glm/common.hpp>
#include <glm/vec2.hpp>

#include "gabor/filter.h"
#include "gabor/noise.h"

namespace gabor {

// The cells of row dj (relative to x's cell, x at `frac` within it, cells of side r, invR =
// 1 / r) whose impulses can lie within the support ellipse: [lo, hi], false when it has none.
inline bool supportRowCells(const FootprintFilter& fp, glm::vec2 frac, int dj, double r,
                            double invR, int& lo, int& hi) {
    // d = x - impulse; impulses of this row have d.y in [(frac.y - dj - 1) r, (frac.y - dj) r].
    double dxLo, dxHi;
    fp.rowExtent((frac.y - dj - 1.0) * r, (frac.y - dj) * r, dxLo, dxHi);
    if (dxLo > dxHi) return false;
    lo = static_cast<int>(std::floor(frac.x - dxHi * invR));
    hi = static_cast<int>(std::floor(frac.x - dxLo * invR));
    return true;
}

// Calls cellSum(cell, ox, oy) for every cell of side r holding impulses whose filtered kernel
// can reach x, where (ox, oy) is x's offset from the cell's corner in cell units; returns the sum
// of what it returns. Offsets are formed from x's fractional cell position, as the unfiltered
// evaluator does, so they keep their precision far from the origin.
template <class CellSum>
float forEachSupportCell(const GaborNoise& noise, glm::vec2 x, const FootprintFilter& fp,
                         CellSum&& cellSum) {
    const float r = noise.radius();
    const glm::vec2 xc = x / r;
    const glm::vec2 base = glm::floor(xc);
    const glm::vec2 frac = xc - base;
    const glm::ivec2 cell(base);
    const double invR = 1.0 / r;
    const glm::dvec2 h = fp.supportHalfExtent() * invR;  // in cell units
    // Impulse y (cell units, relative to the base cell) lies in [frac.y - h.y, frac.y + h.y].
    const int jLo = static_cast<int>(std::floor(frac.y - h.y));
    const int jHi = static_cast<int>(std::floor(frac.y + h.y));
    float sum = 0.0f;
    for (int dj = jLo; dj <= jHi; ++dj) {
        int iLo, iHi;
        if (!supportRowCells(fp, frac, dj, r, invR, iLo, iHi)) continue;
        const float oy = frac.y - static_cast<float>(dj);
        for (int di = iLo; di <= iHi; ++di) {
            sum += cellSum(cell + glm::ivec2(di, dj), frac.x - static_cast<float>(di), oy);
        }
    }
    return sum;
}

// Beyond 2^24 cells from the origin a float point has no fractional cell position left (and
// the cell index would soon overflow): such points, and non-finite ones, get the mean.
inline bool usablePoint(glm::vec2 x, float r) {
    const float limit = 0x1p24f * r;
    return std::abs(x.x) < limit && std::abs(x.y) < limit;  // false for NaN too
}

// Sum over one cell's impulses of w exp(-t) cos(phase), counting the kernels kept.
float filteredCellSumScalar(const FootprintFilter::Coefficients& c, const CellImpulses& imp,
                            float ox, float oy, float r, int& kernels);

}  // namespace gabor
