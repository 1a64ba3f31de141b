#include "aliasing/crops.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gabortrace {

std::optional<Crop> densestCrop(std::span<const std::uint8_t> mask, int w, int h) {
    const int cw = std::min(w, std::max(8, w / 4)), ch = std::min(h, std::max(8, h / 4));
    // Summed-area table: sum[(y)(w + 1) + x] = mask pixels above and left of (x, y).
    std::vector<long> sum(static_cast<std::size_t>(w + 1) * (h + 1), 0);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            sum[(y + 1) * (w + 1) + x + 1] = mask[static_cast<std::size_t>(y) * w + x] +
                                             sum[y * (w + 1) + x + 1] + sum[(y + 1) * (w + 1) + x] -
                                             sum[y * (w + 1) + x];
        }
    }
    long best = 0;
    int bx = 0, by = 0;
    for (int y = 0; y + ch <= h; ++y) {
        for (int x = 0; x + cw <= w; ++x) {
            const long n = sum[(y + ch) * (w + 1) + x + cw] - sum[y * (w + 1) + x + cw] -
                           sum[(y + ch) * (w + 1) + x] + sum[y * (w + 1) + x];
            if (n > best) best = n, bx = x, by = y;
        }
    }
    if (best < 16) return std::nullopt;
    return Crop{"far field", bx, by, cw, ch};
}

std::optional<Crop> belowFirstRowCrop(std::span<const std::uint8_t> mask, int w, int h) {
    int firstRow = 0;
    while (firstRow < h && !mask[static_cast<std::size_t>(firstRow) * w])
        ++firstRow;
    if (firstRow >= h) return std::nullopt;
    const int cropH = std::max(1, std::min((h - firstRow) / 4, h / 6));
    return Crop{"far field", w / 4, firstRow, std::max(1, w / 2), cropH};
}

nlohmann::json cropJson(const Crop& c) {
    return {{"name", c.name}, {"x", c.x}, {"y", c.y}, {"w", c.width}, {"h", c.height}};
}

}  // namespace gabortrace
