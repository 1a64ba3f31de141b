#include "gabor/spectrum.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "gabor/statistics.h"

namespace gabor {
namespace {

// FFTW's planner is not thread-safe; execution of distinct plans is.
std::mutex& plannerMutex() {
    static std::mutex m;
    return m;
}

}  // namespace

SpectrumImage measureSpectrum(std::span<const float> tile, int width, int height,
                              double pixelsPerUnit) {
    if (width <= 0 || height <= 0 || tile.size() != static_cast<std::size_t>(width) * height) {
        throw std::invalid_argument("measureSpectrum: tile size does not match width x height");
    }
    const std::size_t n = tile.size();
    double mean = 0.0;
    for (float v : tile) mean += v;
    mean /= static_cast<double>(n);

    const int halfW = width / 2 + 1;
    double* in = fftw_alloc_real(n);
    fftw_complex* out = fftw_alloc_complex(static_cast<std::size_t>(height) * halfW);
    if (in == nullptr || out == nullptr) {
        fftw_free(in);
        fftw_free(out);
        throw std::bad_alloc();
    }
    fftw_plan plan;
    {
        std::lock_guard lock(plannerMutex());
        plan = fftw_plan_dft_r2c_2d(height, width, in, out, FFTW_ESTIMATE);
    }
    for (std::size_t k = 0; k < n; ++k) in[k] = tile[k] - mean;
    fftw_execute(plan);

    SpectrumImage s;
    s.width = width;
    s.height = height;
    s.binWidth = {pixelsPerUnit / width, pixelsPerUnit / height};
    s.density.assign(n, 0.0);
    // |X_k|^2 / n^2 is the power in bin k (sums to the variance); divide by the bin area
    // to get a density.
    const double binArea = s.binWidth.x * s.binWidth.y;
    const double norm = 1.0 / (static_cast<double>(n) * static_cast<double>(n) * binArea);
    for (int ky = 0; ky < height; ++ky) {
        for (int kx = 0; kx < width; ++kx) {
            // The r2c output holds kx <= width/2; the rest follows from Hermitian symmetry.
            int sx = kx, sy = ky;
            if (kx >= halfW) {  // |X|^2 is the same for a value and its conjugate
                sx = width - kx;
                sy = (height - ky) % height;
            }
            const fftw_complex& c = out[static_cast<std::size_t>(sy) * halfW + sx];
            const double p = (c[0] * c[0] + c[1] * c[1]) * norm;
            const int i = (kx + width / 2) % width;
            const int j = (ky + height / 2) % height;
            s.density[static_cast<std::size_t>(j) * width + i] = p;
            s.totalPower += p * binArea;
        }
    }
    {
        std::lock_guard lock(plannerMutex());
        fftw_destroy_plan(plan);
    }
    fftw_free(in);
    fftw_free(out);
    return s;
}

SpectrumImage analyticSpectrumImage(const GaborParams& params, int width, int height,
                                    double pixelsPerUnit) {
    SpectrumImage s;
    s.width = width;
    s.height = height;
    s.binWidth = {pixelsPerUnit / width, pixelsPerUnit / height};
    s.density.resize(static_cast<std::size_t>(width) * height);
    const double binArea = s.binWidth.x * s.binWidth.y;
    for (int j = 0; j < height; ++j) {
        for (int i = 0; i < width; ++i) {
            const double v = analyticSpectrum(params, s.frequency(i, j));
            s.density[static_cast<std::size_t>(j) * width + i] = v;
            s.totalPower += v * binArea;
        }
    }
    return s;
}

std::vector<double> radialAverage(const SpectrumImage& s, int bins) {
    std::vector<double> sum(bins, 0.0);
    std::vector<int> count(bins, 0);
    const double nyquist = std::min(s.binWidth.x * (s.width / 2), s.binWidth.y * (s.height / 2));
    for (int j = 0; j < s.height; ++j) {
        for (int i = 0; i < s.width; ++i) {
            const glm::dvec2 f = s.frequency(i, j);
            const double rho = std::sqrt(f.x * f.x + f.y * f.y);
            const int b = static_cast<int>(rho / nyquist * bins);
            if (b < 0 || b >= bins) continue;
            sum[b] += s.at(i, j);
            ++count[b];
        }
    }
    for (int b = 0; b < bins; ++b) sum[b] = count[b] > 0 ? sum[b] / count[b] : 0.0;
    return sum;
}

}  // namespace gabor
