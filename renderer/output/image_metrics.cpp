#include "output/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace gabortrace {
namespace {

void requireSameShape(const ImageView& a, const ImageView& b) {
    if (a.width != b.width || a.height != b.height || a.channels != b.channels ||
        a.pixels.size() != a.pixelCount() * static_cast<std::size_t>(a.channels) ||
        b.pixels.size() != a.pixels.size()) {
        throw std::invalid_argument("image metrics: the images differ in size or layout");
    }
}

}  // namespace

double rmse(const ImageView& a, const ImageView& b, std::span<const std::uint8_t> mask) {
    requireSameShape(a, b);
    if (!mask.empty() && mask.size() != a.pixelCount()) {
        throw std::invalid_argument("image metrics: the mask differs in size from the images");
    }
    const auto nc = static_cast<std::size_t>(a.channels);
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t p = 0; p < a.pixelCount(); ++p) {
        if (!mask.empty() && mask[p] == 0) continue;
        for (std::size_t c = 0; c < nc; ++c) {
            const double d = static_cast<double>(a.pixels[p * nc + c]) - b.pixels[p * nc + c];
            sum += d * d;
        }
        n += nc;
    }
    return n == 0 ? std::numeric_limits<double>::quiet_NaN() : std::sqrt(sum / n);
}

double relativeMse(const ImageView& test, const ImageView& reference,
                   std::span<const std::uint8_t> mask) {
    requireSameShape(test, reference);
    if (!mask.empty() && mask.size() != test.pixelCount()) {
        throw std::invalid_argument("image metrics: the mask differs in size from the images");
    }
    const auto nc = static_cast<std::size_t>(test.channels);
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t p = 0; p < test.pixelCount(); ++p) {
        if (!mask.empty() && mask[p] == 0) continue;
        for (std::size_t c = 0; c < nc; ++c) {
            const double y = reference.pixels[p * nc + c];
            const double d = static_cast<double>(test.pixels[p * nc + c]) - y;
            sum += d * d / (y * y + 0.01);
        }
        n += nc;
    }
    return n == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / n;
}

double psnr(double mse, double peak) {
    if (!(mse > 0.0)) return 100.0;
    return std::min(100.0, 10.0 * std::log10(peak * peak / mse));
}

double maxValue(const ImageView& image, std::span<const std::uint8_t> mask) {
    if (!mask.empty() && mask.size() != image.pixelCount()) {
        throw std::invalid_argument("image metrics: the mask differs in size from the image");
    }
    const auto nc = static_cast<std::size_t>(image.channels);
    double m = -std::numeric_limits<double>::infinity();
    for (std::size_t p = 0; p < image.pixelCount(); ++p) {
        if (!mask.empty() && mask[p] == 0) continue;
        for (std::size_t c = 0; c < nc; ++c) m = std::max(m, double(image.pixels[p * nc + c]));
    }
    return m;
}

BandErrors bandRmse(const ImageView& a, const ImageView& b, std::span<const int> labels,
                    int bands) {
    requireSameShape(a, b);
    if (labels.size() != a.pixelCount()) {
        throw std::invalid_argument(
            "image metrics: the band labels differ in size from the images");
    }
    if (bands < 0) throw std::invalid_argument("image metrics: negative band count");
    const auto nc = static_cast<std::size_t>(a.channels);
    std::vector<double> sum(static_cast<std::size_t>(bands), 0.0);
    BandErrors e;
    e.count.assign(static_cast<std::size_t>(bands), 0);
    for (std::size_t p = 0; p < a.pixelCount(); ++p) {
        const int k = labels[p];
        if (k < 0) continue;
        if (k >= bands) throw std::invalid_argument("image metrics: band label out of range");
        for (std::size_t c = 0; c < nc; ++c) {
            const double d = static_cast<double>(a.pixels[p * nc + c]) - b.pixels[p * nc + c];
            sum[static_cast<std::size_t>(k)] += d * d;
        }
        ++e.count[static_cast<std::size_t>(k)];
    }
    e.rmse.resize(static_cast<std::size_t>(bands));
    for (std::size_t k = 0; k < e.rmse.size(); ++k) {
        e.rmse[k] = e.count[k] == 0 ? std::numeric_limits<double>::quiet_NaN()
                                    : std::sqrt(sum[k] / (e.count[k] * nc));
    }
    return e;
}

std::vector<float> absoluteDifference(const ImageView& a, const ImageView& b) {
    requireSameShape(a, b);
    std::vector<float> d(a.pixels.size());
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = std::abs(a.pixels[i] - b.pixels[i]);
    return d;
}

Banding quantileBands(std::span<const double> key, int bands) {
    if (bands < 1) throw std::invalid_argument("image metrics: at least one band is needed");
    Banding result;
    result.labels.assign(key.size(), -1);
    std::vector<std::size_t> order;
    order.reserve(key.size());
    for (std::size_t p = 0; p < key.size(); ++p) {
        if (!std::isnan(key[p])) order.push_back(p);
    }
    // Ties broken by index, so the banding is deterministic.
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return key[x] < key[y] || (key[x] == key[y] && x < y);
    });
    const std::size_t n = order.size();
    result.edges.assign(static_cast<std::size_t>(bands) + 1,
                        std::numeric_limits<double>::quiet_NaN());
    for (std::size_t r = 0; r < n; ++r) {
        const auto k = static_cast<int>(r * static_cast<std::size_t>(bands) / n);
        result.labels[order[r]] = k;
        if (std::isnan(result.edges[static_cast<std::size_t>(k)])) {
            result.edges[static_cast<std::size_t>(k)] = key[order[r]];
        }
    }
    if (n > 0) result.edges.back() = key[order.back()];
    return result;
}

}  // namespace gabortrace
