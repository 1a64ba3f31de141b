#include "gabortrace/distribution.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gabortrace {

Distribution1D::Distribution1D(std::span<const float> weights)
    : weights_(weights.begin(), weights.end()) {
    const std::size_t n = weights_.size();
    if (n == 0) throw std::invalid_argument("Distribution1D: no weights");
    double sum = 0.0;
    for (float& w : weights_) {
        if (!(w >= 0.0f) || !std::isfinite(w)) w = 0.0f;
        sum += w;
    }
    if (sum <= 0.0) {
        std::fill(weights_.begin(), weights_.end(), 1.0f);
        sum = static_cast<double>(n);
        integral_ = 0.0f;
    } else {
        integral_ = static_cast<float>(sum / static_cast<double>(n));
    }
    cdf_.resize(n + 1);
    probability_.resize(n);
    cdf_[0] = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        probability_[i] = static_cast<float>(weights_[i] / sum);
        cdf_[i + 1] = cdf_[i] + weights_[i] / sum;
    }
    cdf_[n] = 1.0;
}

std::size_t Distribution1D::sampleDiscrete(float u, float* probability, float* remapped) const {
    // The last bin whose cdf start is <= u; bins of zero weight are never chosen because
    // their start equals the next bin's start.
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), static_cast<double>(u));
    std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - cdf_.begin()) - 1));
    i = std::min(i, weights_.size() - 1);
    while (probability_[i] == 0.0f && i > 0) --i;  // u == 1 - ulp landing past the last bin
    if (probability) *probability = probability_[i];
    if (remapped) {
        const double width = cdf_[i + 1] - cdf_[i];
        const double r = width > 0.0 ? (u - cdf_[i]) / width : 0.0;
        *remapped = std::clamp(static_cast<float>(r), 0.0f, 0x1.fffffep-1f);
    }
    return i;
}

float Distribution1D::sampleContinuous(float u, float* pdf, std::size_t* bin) const {
    float offset = 0.0f;
    const std::size_t i = sampleDiscrete(u, nullptr, &offset);
    const float n = static_cast<float>(weights_.size());
    if (pdf) *pdf = probability_[i] * n;
    if (bin) *bin = i;
    return std::min((static_cast<float>(i) + offset) / n, 0x1.fffffep-1f);
}

float Distribution1D::continuousPdf(float x) const {
    const std::size_t n = weights_.size();
    const std::size_t i =
        std::min(n - 1, static_cast<std::size_t>(std::max(0.0f, x) * static_cast<float>(n)));
    return probability_[i] * static_cast<float>(n);
}

Distribution2D::Distribution2D(std::span<const float> weights, int width, int height)
    : width_(width), height_(height) {
    if (width <= 0 || height <= 0 ||
        weights.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
        throw std::invalid_argument("Distribution2D: weights do not match the size");
    }
    rows_.reserve(static_cast<std::size_t>(height));
    std::vector<float> rowIntegrals(static_cast<std::size_t>(height));
    for (int y = 0; y < height; ++y) {
        rows_.emplace_back(weights.subspan(static_cast<std::size_t>(y) * width, width));
        rowIntegrals[y] = rows_.back().integral();
    }
    marginal_ = Distribution1D(rowIntegrals);
}

glm::vec2 Distribution2D::sample(glm::vec2 u, float* pdf) const {
    float pdfV = 0.0f, pdfU = 0.0f;
    std::size_t row = 0;
    const float v = marginal_.sampleContinuous(u.y, &pdfV, &row);
    const float x = rows_[row].sampleContinuous(u.x, &pdfU);
    if (pdf) *pdf = pdfV * pdfU;
    return {x, v};
}

float Distribution2D::pdf(glm::vec2 uv) const {
    const std::size_t row = std::min<std::size_t>(
        height_ - 1, static_cast<std::size_t>(std::max(0.0f, uv.y) * static_cast<float>(height_)));
    return marginal_.continuousPdf(uv.y) * rows_[row].continuousPdf(uv.x);
}

}  // namespace gabortrace
