// The zooms of the experiments report's montage (manifest.json "crops"): where the far field,
// whose aliasing the experiments are about, is large enough to see.
#pragma once

#include <optional>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

namespace gabortrace {

struct Crop {
    std::string name;
    int x = 0, y = 0, width = 0, height = 0;
};

// A quarter of the image in each direction (at least 8 px, at most the image), placed where it
// holds the most pixels of `mask`, the topmost and then leftmost such place; nothing when even
// that holds fewer than 16. Named "far field".
std::optional<Crop> densestCrop(std::span<const std::uint8_t> mask, int width, int height);

// The rows just below the first row where `mask` starts (its pixel in column 0 set), a quarter
// of what lies below it but at most a sixth of the image high, the middle half of the image
// wide: the plane's far band under the horizon. Nothing when no row starts. Named "far field".
std::optional<Crop> belowFirstRowCrop(std::span<const std::uint8_t> mask, int width, int height);

// {"name", "x", "y", "w", "h"}, as the manifest writes it.
nlohmann::json cropJson(const Crop& crop);

}  // namespace gabortrace
