#include "sampling/distribution.h"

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
    probability_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        probability_[i] = static_cast<float>(weights_[i] / sum);

    // Vose's construction of the alias table: bins below the mean lend their remainder to
    // bins above it, so every bin of the table holds exactly 1/n of the probability.
    aliasThreshold_.assign(n, 1.0f);
    alias_.resize(n);
    std::vector<double> scaled(n);
    std::vector<std::uint32_t> small, large;
    for (std::size_t i = 0; i < n; ++i) {
        alias_[i] = static_cast<std::uint32_t>(i);
        scaled[i] = weights_[i] / sum * static_cast<double>(n);
        (scaled[i] < 1.0 ? small : large).push_back(static_cast<std::uint32_t>(i));
    }
    while (!small.empty() && !large.empty()) {
        const std::uint32_t s = small.back(), l = large.back();
        small.pop_back();
        aliasThreshold_[s] = static_cast<float>(scaled[s]);
        alias_[s] = l;
        scaled[l] -= 1.0 - scaled[s];
        if (scaled[l] < 1.0) {
            large.pop_back();
            small.push_back(l);
        }
    }
    // What is left is 1 up to rounding: such bins keep themselves.
    for (std::uint32_t i : small)
        aliasThreshold_[i] = weights_[i] > 0.0f ? 1.0f : 0.0f;
    for (std::uint32_t i : large)
        aliasThreshold_[i] = 1.0f;
    for (std::size_t i = 0; i < n; ++i) {
        // A bin of zero weight always defers to its alias; if rounding left it with itself as
        // alias, point it at some bin that has weight.
        if (weights_[i] == 0.0f && alias_[i] == i) {
            aliasThreshold_[i] = 0.0f;
            for (std::size_t j = 0; j < n; ++j) {
                if (weights_[j] > 0.0f) {
                    alias_[i] = static_cast<std::uint32_t>(j);
                    break;
                }
            }
        }
    }
}

std::size_t Distribution1D::sampleDiscrete(float u, float* probability, float* remapped) const {
    const std::size_t n = weights_.size();
    const float x = u * static_cast<float>(n);
    const std::size_t cell = std::min(static_cast<std::size_t>(x), n - 1);
    const float f = std::clamp(x - static_cast<float>(cell), 0.0f, 0x1.fffffep-1f);
    const float t = aliasThreshold_[cell];
    std::size_t i;
    float r;
    if (f < t) {
        i = cell;
        r = f / t;
    } else {
        i = alias_[cell];
        r = (f - t) / (1.0f - t);
    }
    if (probability) *probability = probability_[i];
    if (remapped) *remapped = std::clamp(r, 0.0f, 0x1.fffffep-1f);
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
