#include "output/noise_image.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

#include "gabor/filter.h"
#include "gabor/spectrum.h"
#include "gabor/statistics.h"
#include "output/image_output.h"

namespace gabortrace {
namespace {

// Runs body(j) for every row j in [0, height) on the current arena.
template <typename Body>
void forEachRow(int height, const Body& body) {
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& r) {
        for (int j = r.begin(); j != r.end(); ++j)
            body(j);
    });
}

DisplayImage makeImage(int width, int height, int channels) {
    DisplayImage img;
    img.width = width;
    img.height = height;
    img.channels = channels;
    img.pixels.resize(static_cast<std::size_t>(width) * height * channels);
    return img;
}

void putPixel(DisplayImage& img, int i, int j, float grey, const ColorRamp* ramp) {
    float* p = &img.pixels[(static_cast<std::size_t>(j) * img.width + i) * img.channels];
    if (ramp == nullptr) {
        p[0] = grey;
    } else {
        const glm::vec3 c = (*ramp)(grey);
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
    }
}

// Hann window of n samples, sampled at pixel centres so it is symmetric and never exactly 0
// (a one-pixel tile keeps its sample).
std::vector<double> hannWindow(int n) {
    std::vector<double> w(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
        const double s = std::sin(std::numbers::pi * (k + 0.5) / n);
        w[static_cast<std::size_t>(k)] = s * s;
    }
    return w;
}

}  // namespace

glm::dmat2 NoiseViewport::footprint() const {
    return glm::dmat2(1.0 / scale, 0.0, 0.0, stretch / scale);
}

NoiseRaster renderNoise(const gabor::GaborNoise& noise, int width, int height, double scale) {
    NoiseViewport view;
    view.scale = scale;
    return *renderNoiseView(noise, width, height, view);
}

std::optional<NoiseRaster> renderNoiseView(const gabor::GaborNoise& noise, int width, int height,
                                           const NoiseViewport& view,
                                           const std::function<bool()>& cancelled) {
    const double scale = view.scale;
    if (width <= 0 || height <= 0 || !(scale > 0.0) || !std::isfinite(scale)) {
        throw std::invalid_argument("renderNoise: size must be positive and scale finite > 0");
    }
    if (!(view.stretch >= 1.0) || !std::isfinite(view.stretch) || !std::isfinite(view.origin.x) ||
        !std::isfinite(view.origin.y)) {
        throw std::invalid_argument("renderNoise: stretch must be finite >= 1, origin finite");
    }
    NoiseRaster raster;
    raster.width = width;
    raster.height = height;
    raster.values.resize(static_cast<std::size_t>(width) * height);
    const glm::vec2 step(static_cast<float>(1.0 / scale), 0.0f);
    const auto x0 = static_cast<float>(view.origin.x + 0.5 / scale);
    // Built once: the footprint is the same at every pixel of an affine view.
    std::optional<gabor::FootprintFilter> filter;
    if (view.filtered) filter.emplace(noise, view.footprint());
    std::atomic<bool> stop{false};
    forEachRow(height, [&](int j) {
        if (stop.load(std::memory_order_relaxed)) return;
        if (cancelled && cancelled()) {
            stop = true;
            return;
        }
        const float y = static_cast<float>(view.origin.y + (j + 0.5) / scale * view.stretch);
        const auto w = static_cast<std::size_t>(width);
        const std::span<float> row = std::span<float>(raster.values).subspan(j * w, w);
        if (!filter) {
            noise.evaluateRow(glm::vec2(x0, y), step, row);
            return;
        }
        for (std::size_t i = 0; i < w; ++i) {
            const auto x =
                static_cast<float>(view.origin.x + (static_cast<double>(i) + 0.5) / scale);
            row[i] = gabor::evaluateFiltered(noise, glm::vec2(x, y), *filter);
        }
    });
    if (stop) return std::nullopt;
    return raster;
}

float displayValue(float n, double sigma) {
    if (!(sigma > 0.0)) return 0.5f;
    const double v = 0.5 + 0.5 * static_cast<double>(n) / (3.0 * sigma);
    if (!(v > 0.0)) return 0.0f;  // NaN included
    return static_cast<float>(std::min(v, 1.0));
}

DisplayImage mapNoise(const NoiseRaster& raster, double sigma, const ColorRamp* ramp) {
    DisplayImage img = makeImage(raster.width, raster.height, ramp ? 3 : 1);
    forEachRow(raster.height, [&](int j) {
        for (int i = 0; i < raster.width; ++i) {
            putPixel(img, i, j, displayValue(raster.at(i, j), sigma), ramp);
        }
    });
    return img;
}

DisplayImage shadeHeightField(const NoiseRaster& raster, double sigma, const ColorRamp* ramp,
                              const HeightShading& shading) {
    const int w = raster.width, h = raster.height;
    const float invSigma = sigma > 0.0 ? static_cast<float>(1.0 / sigma) : 0.0f;
    // Gradient of n / sigma per pixel; a one-pixel image has none.
    auto gradient = [&](int i, int j) {
        const int il = std::max(i - 1, 0), ir = std::min(i + 1, w - 1);
        const int ju = std::max(j - 1, 0), jd = std::min(j + 1, h - 1);
        const float gx = ir > il ? (raster.at(ir, j) - raster.at(il, j)) / float(ir - il) : 0.0f;
        const float gy = jd > ju ? (raster.at(i, jd) - raster.at(i, ju)) / float(jd - ju) : 0.0f;
        return glm::vec2(gx, gy) * invSigma;
    };

    // Mean squared slope, summed per row and then in row order so the figure (and the image)
    // does not depend on the thread count.
    std::vector<double> rowSum(static_cast<std::size_t>(h), 0.0);
    forEachRow(h, [&](int j) {
        double s = 0.0;
        for (int i = 0; i < w; ++i) {
            const glm::vec2 g = gradient(i, j);
            s += static_cast<double>(g.x) * g.x + static_cast<double>(g.y) * g.y;
        }
        rowSum[static_cast<std::size_t>(j)] = s;
    });
    double total = 0.0;
    for (double s : rowSum)
        total += s;
    const double rms = std::sqrt(total / (static_cast<double>(w) * h));
    const float k = rms > 0.0 ? static_cast<float>(shading.rmsSlope / rms) : 0.0f;

    const glm::vec3 l = glm::normalize(shading.toLight);
    const float a = shading.ambient;
    const float flat = a + (1.0f - a) * std::max(l.z, 0.0f);
    const float norm = flat > 0.0f ? 1.0f / flat : 1.0f;
    const float greyLinear = srgbToLinear(shading.grey);

    DisplayImage img = makeImage(w, h, ramp ? 3 : 1);
    forEachRow(h, [&](int j) {
        for (int i = 0; i < w; ++i) {
            const glm::vec2 g = gradient(i, j) * k;
            const glm::vec3 n = glm::normalize(glm::vec3(-g.x, -g.y, 1.0f));
            const float shade = (a + (1.0f - a) * std::max(glm::dot(n, l), 0.0f)) * norm;
            float* p = &img.pixels[(static_cast<std::size_t>(j) * w + i) * img.channels];
            if (ramp == nullptr) {
                p[0] = linearToSrgb(greyLinear * shade);
            } else {
                const glm::vec3 c = (*ramp)(displayValue(raster.at(i, j), sigma));
                for (int ch = 0; ch < 3; ++ch)
                    p[ch] = linearToSrgb(srgbToLinear(c[ch]) * shade);
            }
        }
    });
    return img;
}

double automaticSpectrumZoom(const gabor::GaborParams& params, double scale, int width,
                             int height) {
    const double f0 = params.type == gabor::NoiseType::BandLimited ? params.F0Max : params.F0;
    const double band = (f0 + 3.0 * params.a) * 1.15;  // 15% margin beyond the band
    const double nyquist = 0.5 * scale;
    const double maxZoom = std::max(1.0, std::floor(std::min(width, height) / 32.0));
    if (!(band > 0.0)) return maxZoom;
    return std::clamp(std::floor(nyquist / band), 1.0, maxZoom);
}

DisplayImage spectrumView(const NoiseRaster& raster, const gabor::GaborParams& params, double scale,
                          const SpectrumViewOptions& options, const ColorRamp* ramp) {
    if (!(options.zoom >= 1.0) || !std::isfinite(options.zoom)) {
        throw std::invalid_argument("spectrum zoom must be finite and >= 1");
    }
    if (!(options.decades > 0.0) || !std::isfinite(options.decades)) {
        throw std::invalid_argument("spectrum decades must be finite and > 0");
    }
    // The central tile of at most kMaxSpectrumTile per axis.
    const int tw = std::min(raster.width, kMaxSpectrumTile);
    const int th = std::min(raster.height, kMaxSpectrumTile);
    const int ox = (raster.width - tw) / 2, oy = (raster.height - th) / 2;
    double mean = 0.0;
    for (int j = 0; j < th; ++j) {
        for (int i = 0; i < tw; ++i)
            mean += raster.at(i + ox, j + oy);
    }
    mean /= static_cast<double>(tw) * th;
    // A Hann window tapers the tile to zero at its border: unwindowed, the jump between
    // opposite edges of a non-periodic image leaks power along both frequency axes, a bright
    // cross decades above the noise's own tail. Dividing by the window's RMS keeps the
    // density's scale (and the total power, on average) comparable with the analytic one.
    const std::vector<double> hx = hannWindow(tw), hy = hannWindow(th);
    double rms2x = 0.0, rms2y = 0.0;
    for (double v : hx)
        rms2x += v * v;
    for (double v : hy)
        rms2y += v * v;
    const double gain = 1.0 / std::sqrt(rms2x / tw * rms2y / th);
    std::vector<float> tile(static_cast<std::size_t>(tw) * th);
    for (int j = 0; j < th; ++j) {
        for (int i = 0; i < tw; ++i) {
            tile[static_cast<std::size_t>(j) * tw + i] = static_cast<float>(
                (raster.at(i + ox, j + oy) - mean) * hx[static_cast<std::size_t>(i)] *
                hy[static_cast<std::size_t>(j)] * gain);
        }
    }
    const gabor::SpectrumImage measured = gabor::measureSpectrum(tile, tw, th, scale);

    // Panel pixel p shows bin size/2 + floor((p + 0.5 - size/2) / zoom): DC stays at the centre.
    auto binOf = [&](int p, int size) {
        const double offset = (p + 0.5 - size / 2) / options.zoom;
        return std::clamp(size / 2 + static_cast<int>(std::floor(offset)), 0, size - 1);
    };
    const int bx0 = binOf(0, tw), bx1 = binOf(tw - 1, tw);
    const int by0 = binOf(0, th), by1 = binOf(th - 1, th);
    const int bw = bx1 - bx0 + 1, bh = by1 - by0 + 1;

    // The analytic spectrum on the measured grid, only over the bins on show.
    std::vector<double> analytic(static_cast<std::size_t>(bw) * bh);
    forEachRow(bh, [&](int r) {
        for (int c = 0; c < bw; ++c) {
            analytic[static_cast<std::size_t>(r) * bw + c] =
                gabor::analyticSpectrum(params, measured.frequency(bx0 + c, by0 + r));
        }
    });
    double peak = 0.0;
    for (double v : analytic)
        peak = std::max(peak, v);
    if (!(peak > 0.0)) peak = std::numeric_limits<double>::min();

    const double logPeak = std::log10(peak);
    auto toDisplay = [&](double density) {
        if (!(density > 0.0)) return 0.0f;
        const double t = 1.0 + (std::log10(density) - logPeak) / options.decades;
        return static_cast<float>(std::clamp(t, 0.0, 1.0));
    };

    const int sep = std::max(options.separatorWidth, 0);
    DisplayImage img = makeImage(2 * tw + sep, th, ramp ? 3 : 1);
    forEachRow(th, [&](int q) {
        const int bj = binOf(q, th);
        for (int p = 0; p < tw; ++p) {
            const int bi = binOf(p, tw);
            putPixel(img, p, q, toDisplay(measured.at(bi, bj)), ramp);
            putPixel(img, tw + sep + p, q,
                     toDisplay(analytic[static_cast<std::size_t>(bj - by0) * bw + (bi - bx0)]),
                     ramp);
        }
        for (int s = 0; s < sep; ++s) {
            float* px =
                &img.pixels[(static_cast<std::size_t>(q) * img.width + tw + s) * img.channels];
            std::fill_n(px, img.channels, 1.0f);
        }
    });
    return img;
}

}  // namespace gabortrace
