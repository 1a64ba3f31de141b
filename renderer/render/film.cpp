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
        p.rgb[c] += s.radiance[c];
    if (s.hit) {
        p.alpha += 1.0;
        for (int c = 0; c < 3; ++c) {
            p.albedo[c] += s.albedo[c];
            p.normal[c] += s.normal[c];
        }
        p.depth += s.depth;
        p.uv[0] += s.uv.x;
        p.uv[1] += s.uv.y;
        p.footprint += s.footprint;
        p.footprintRadii += s.footprintRadii;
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
                o[c] = static_cast<float>(p.rgb[c] / valid);
            o[3] = static_cast<float>(p.alpha / valid);
            // Albedo and normal average over all samples (edges blend with the background's
            // zero).
            for (int c = 0; c < 3; ++c) {
                o[4 + c] = static_cast<float>(p.albedo[c] / valid);
                o[7 + c] = static_cast<float>(p.normal[c] / valid);
            }
        }
        // Depth, uv and footprint average over the samples that hit, 0 where none did: a
        // blend with the background would be a value no surface in the pixel has.
        if (p.hits > 0) {
            o[10] = static_cast<float>(p.depth / p.hits);
            o[12] = static_cast<float>(p.uv[0] / p.hits);
            o[13] = static_cast<float>(p.uv[1] / p.hits);
            o[14] = static_cast<float>(p.footprint / p.hits);
            o[15] = static_cast<float>(p.footprintRadii / p.hits);
        }
        o[11] = static_cast<float>(p.count);
    }
    return out;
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
