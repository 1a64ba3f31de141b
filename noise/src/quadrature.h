// Composite Gauss-Legendre quadrature for the library's analytic statistics (spectra and
// variances averaged over a noise's distribution of frequencies). Internal to noise/.
#pragma once

#include <array>
#include <cstddef>

namespace gabor::detail {

// 8-point Gauss-Legendre nodes and weights on [-1, 1].
inline constexpr std::array<double, 8> kGaussLegendreNodes = {
    -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
    0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
inline constexpr std::array<double, 8> kGaussLegendreWeights = {
    0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
    0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

// Mean of g over [lo, hi] by composite 8-point Gauss-Legendre with `panels` panels; g(lo) when
// the range is empty (a degenerate range is a fixed value, not an error).
template <class G>
double meanOver(double lo, double hi, int panels, G&& g) {
    if (!(hi > lo)) return g(lo);
    const double h = (hi - lo) / panels;
    double sum = 0.0;
    for (int p = 0; p < panels; ++p) {
        const double mid = lo + (p + 0.5) * h;
        for (std::size_t k = 0; k < kGaussLegendreNodes.size(); ++k) {
            sum += kGaussLegendreWeights[k] * g(mid + 0.5 * h * kGaussLegendreNodes[k]);
        }
    }
    return sum / (2.0 * panels);
}

}  // namespace gabor::detail
