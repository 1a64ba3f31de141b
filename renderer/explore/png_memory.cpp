#include "explore/png_memory.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <stb_image_write.h>

namespace gabortrace::explore {
namespace {

void appendBytes(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<std::size_t>(size));
}

}  // namespace

std::string encodePng(const DisplayImage& image) {
    if (image.width <= 0 || image.height <= 0 || (image.channels != 1 && image.channels != 3)) {
        throw std::invalid_argument("encodePng: empty image or unsupported channel count");
    }
    std::vector<std::uint8_t> bytes(image.pixels.size());
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        const float v = std::clamp(image.pixels[i], 0.0f, 1.0f);  // NaN becomes 0 below
        bytes[i] = static_cast<std::uint8_t>(v == v ? std::lround(v * 255.0f) : 0);
    }
    // stb's encoder reads this global; 1 (fastest zlib level) is several times quicker than
    // its default of 8 on noise, which compresses poorly anyway.
    static const bool levelSet = (stbi_write_png_compression_level = 1, true);
    (void)levelSet;
    std::string out;
    const int ok =
        stbi_write_png_to_func(appendBytes, &out, image.width, image.height, image.channels,
                               bytes.data(), image.width * image.channels);
    if (ok == 0) throw std::runtime_error("PNG encoding failed");
    return out;
}

}  // namespace gabortrace::explore
