#include "aliasing/error_split.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace gabortrace {

namespace {
// Below this ground-truth albedo the shading term s_g = G / a_g is not measurable.
constexpr double kMinAlbedo = 1e-4;
}  // namespace

ErrorSplit textureLightingSplit(std::span<const float> rgb, std::span<const float> albedo,
                                std::span<const float> gtRgb, std::span<const float> gtAlbedo,
                                std::span<const std::uint8_t> region) {
    if (albedo.size() != rgb.size() || gtRgb.size() != rgb.size() ||
        gtAlbedo.size() != rgb.size() || rgb.size() % 3 != 0) {
        throw std::invalid_argument("texture/lighting split: the layers differ in size");
    }
    const std::size_t pixels = rgb.size() / 3;
    if (!region.empty() && region.size() != pixels)
        throw std::invalid_argument("texture/lighting split: the mask differs in size");
    double texture = 0.0, lighting = 0.0;
    ErrorSplit s;
    for (std::size_t p = 0; p < pixels; ++p) {
        if (!region.empty() && region[p] == 0) continue;
        ++s.pixels;
        for (std::size_t c = 0; c < 3; ++c) {
            const std::size_t k = 3 * p + c;
            const double ag = gtAlbedo[k];
            const double error = static_cast<double>(rgb[k]) - gtRgb[k];
            const double t = ag > kMinAlbedo ? (albedo[k] - ag) * (gtRgb[k] / ag) : 0.0;
            texture += t * t;
            lighting += (error - t) * (error - t);
        }
    }
    const double n = 3.0 * static_cast<double>(s.pixels);
    s.textureRmse = s.pixels ? std::sqrt(texture / n) : std::numeric_limits<double>::quiet_NaN();
    s.lightingRmse = s.pixels ? std::sqrt(lighting / n) : std::numeric_limits<double>::quiet_NaN();
    return s;
}

}  // namespace gabortrace
