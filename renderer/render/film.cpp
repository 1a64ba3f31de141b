#include "render/film.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gabortrace {

Film::Film(int fullWidth, int fullHeight, PixelRect window)
    : fullWidth_(fullWidth), fullHeight_(fullHeight), window_(window) {
    if (fullWidth <= 0 || fullHeight <= 0 || window.empty() || window.x0 < 0 || window.y0 < 0 ||
        window.x1 > fullWidth || window.y1 > fullHeight) {
        throw std::invalid_argument("Film: window outside the image");
    }
    pixels_.resize(static_cast<std::size_t>(window.width()) * window.height());
}

namespace {

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Every value a sample writes into a layer: one NaN (a texture coordinate of 3.4e38 makes
// the albedo's texel lookup NaN) would otherwise poison its pixel in that layer.
bool usable(const SampleResult& s) {
    if (!s.valid || !finite(s.radiance)) return false;
    return !s.hit || (finite(s.albedo) && finite(s.normal) && std::isfinite(s.depth) &&
                      std::isfinite(s.uv.x) && std::isfinite(s.uv.y) &&
                      std::isfinite(s.footprint) && std::isfinite(s.footprintRadii));
}

}  // namespace

void Film::add(int x, int y, const SampleResult& s) {
    Pixel& p = at(x, y);
    ++p.count;
    if (!usable(s)) {
        ++p.invalid;
        return;
    }
    for (int c = 0; c < 3; ++c)
        p.sum[kRgb + c].add(s.radiance[c]);
    if (s.hit) {
        for (int c = 0; c < 3; ++c) {
            p.sum[kAlbedo + c].add(s.albedo[c]);
            p.sum[kNormal + c].add(s.normal[c]);
        }
        p.sum[kDepth].add(s.depth);
        p.sum[kUv].add(s.uv.x);
        p.sum[kUv + 1].add(s.uv.y);
        p.sum[kFootprint].add(s.footprint);
        p.sum[kFootprintRadii].add(s.footprintRadii);
        ++p.hits;
    }
}

const std::vector<std::string>& Film::channelNames() {
    // Beauty, then the first-hit layers; uv and footprint came last so earlier layers keep
    // their positions.
    // clang-format off
    static const std::vector<std::string> names = {
        "R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B", "N.X", "N.Y", "N.Z", "Z",
        "sampleCount", "uv.U", "uv.V", "footprint.noise", "footprint.radii"};
    // clang-format on
    return names;
}

std::vector<float> Film::resolve() const {
    const std::size_t nc = channelNames().size();
    std::vector<float> out(pixels_.size() * nc, 0.0f);
    for (std::size_t i = 0; i < pixels_.size(); ++i) {
        const Pixel& p = pixels_[i];
        float* o = &out[i * nc];
        const std::uint32_t valid = p.count - p.invalid;
        if (valid > 0) {
            for (int c = 0; c < 3; ++c)
                o[c] = static_cast<float>(p.sum[kRgb + c].value() / valid);
            o[3] = static_cast<float>(static_cast<double>(p.hits) / valid);
            // Albedo and normal average over all samples (edges blend with the background's
            // zero).
            for (int c = 0; c < 3; ++c) {
                o[4 + c] = static_cast<float>(p.sum[kAlbedo + c].value() / valid);
                o[7 + c] = static_cast<float>(p.sum[kNormal + c].value() / valid);
            }
        }
        // Depth, uv and footprint average over the samples that hit, 0 where none did: a
        // blend with the background would be a value no surface in the pixel has.
        if (p.hits > 0) {
            o[10] = static_cast<float>(p.sum[kDepth].value() / p.hits);
            o[12] = static_cast<float>(p.sum[kUv].value() / p.hits);
            o[13] = static_cast<float>(p.sum[kUv + 1].value() / p.hits);
            o[14] = static_cast<float>(p.sum[kFootprint].value() / p.hits);
            o[15] = static_cast<float>(p.sum[kFootprintRadii].value() / p.hits);
        }
        o[11] = static_cast<float>(p.count);
    }
    return out;
}

const std::vector<std::string>& Film::exactChannelNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n = {"exact.count", "exact.invalid", "exact.hits"};
        const std::vector<std::string>& layers = channelNames();
        for (const std::string& layer : layers) {
            if (layer == "A" || layer == "sampleCount") continue;
            for (int k = 0; k < ExactSum::kWords; ++k)
                n.push_back("exact." + layer + "." + std::to_string(k));
        }
        return n;
    }();
    return names;
}

std::vector<float> Film::exactState() const {
    const std::size_t nc = exactChannelNames().size();
    std::vector<float> out(pixels_.size() * nc);
    for (std::size_t i = 0; i < pixels_.size(); ++i) {
        const Pixel& p = pixels_[i];
        float* o = &out[i * nc];
        // Counts stay below 2^24 (at most 2^20 samples a pixel), so floats hold them exactly.
        o[0] = static_cast<float>(p.count);
        o[1] = static_cast<float>(p.invalid);
        o[2] = static_cast<float>(p.hits);
        for (int s = 0; s < kSums; ++s) {
            const auto w = p.sum[s].words();
            std::copy(w.begin(), w.end(), o + 3 + s * ExactSum::kWords);
        }
    }
    return out;
}

bool Film::addExactState(const PixelRect& rect, std::span<const float> state) {
    const std::size_t nc = exactChannelNames().size();
    if (rect.empty() || rect.x0 < window_.x0 || rect.y0 < window_.y0 || rect.x1 > window_.x1 ||
        rect.y1 > window_.y1 ||
        state.size() != static_cast<std::size_t>(rect.width()) * rect.height() * nc)
        return false;
    // Decoded in full before anything is added, so a bad value leaves the film unchanged.
    std::vector<Pixel> decoded(static_cast<std::size_t>(rect.width()) * rect.height());
    for (std::size_t i = 0; i < decoded.size(); ++i) {
        const float* v = &state[i * nc];
        std::uint32_t counts[3];
        for (int c = 0; c < 3; ++c) {
            if (!(v[c] >= 0.0f && v[c] < 0x1p24f) || v[c] != std::floor(v[c])) return false;
            counts[c] = static_cast<std::uint32_t>(v[c]);
        }
        Pixel& p = decoded[i];
        p.count = counts[0];
        p.invalid = counts[1];
        p.hits = counts[2];
        if (p.invalid > p.count || p.hits > p.count - p.invalid) return false;
        for (int s = 0; s < kSums; ++s) {
            if (!p.sum[s].setWords(v + 3 + s * ExactSum::kWords)) return false;
        }
    }
    for (int y = rect.y0; y < rect.y1; ++y) {
        for (int x = rect.x0; x < rect.x1; ++x) {
            const Pixel& d =
                decoded[static_cast<std::size_t>(y - rect.y0) * rect.width() + (x - rect.x0)];
            Pixel& p = at(x, y);
            p.count += d.count;
            p.invalid += d.invalid;
            p.hits += d.hits;
            for (int s = 0; s < kSums; ++s)
                p.sum[s] += d.sum[s];
        }
    }
    return true;
}

std::uint64_t Film::invalidSamples() const {
    std::uint64_t n = 0;
    for (const Pixel& p : pixels_)
        n += p.invalid;
    return n;
}

std::uint32_t Film::minSampleCount() const {
    std::uint32_t m = std::numeric_limits<std::uint32_t>::max();
    for (const Pixel& p : pixels_)
        m = std::min(m, p.count);
    return pixels_.empty() ? 0 : m;
}

std::uint32_t Film::sampleCount(int x, int y) const {
    return at(x, y).count;
}

}  // namespace gabortrace
