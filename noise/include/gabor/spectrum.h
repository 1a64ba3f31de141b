// Measured power spectra: the periodogram of a sampled noise tile (FFTW), scaled to a
// spectral density in the same units as analyticSpectrum(), so the two can be compared.
#pragma once

#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "gabor/params.h"

namespace gabor {

// A spectrum on a width x height grid of frequencies, DC at (width/2, height/2).
// Column i is fx = (i - width/2) * binWidth.x, row j is fy = (j - height/2) * binWidth.y,
// in cycles per noise unit (y grows with the row index, as it does in the sampled image).
struct SpectrumImage {
    int width = 0, height = 0;
    glm::dvec2 binWidth{0.0};
    std::vector<double> density;  // power per unit frequency area, row-major
    double totalPower = 0.0;      // sum of density * bin area (Parseval: the tile's variance)

    double at(int i, int j) const { return density[static_cast<std::size_t>(j) * width + i]; }
    glm::dvec2 frequency(int i, int j) const {
        return {(i - width / 2) * binWidth.x, (j - height / 2) * binWidth.y};
    }
};

// Periodogram of a row-major tile sampled at `pixelsPerUnit` samples per noise unit.
// The tile's mean is removed first, so totalPower equals its (population) variance.
SpectrumImage measureSpectrum(std::span<const float> tile, int width, int height,
                              double pixelsPerUnit);

// analyticSpectrum() sampled on the same grid as a measured spectrum of that size.
SpectrumImage analyticSpectrumImage(const GaborParams& params, int width, int height,
                                    double pixelsPerUnit);

// Radial average of a spectrum in `bins` rings out to the Nyquist radius; returns the mean
// density per ring (rings with no bins get 0).
std::vector<double> radialAverage(const SpectrumImage& spectrum, int bins);

}  // namespace gabor
