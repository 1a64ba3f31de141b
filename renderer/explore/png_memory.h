// PNG files in memory, for HTTP responses: 8-bit grey or RGB from display values in [0, 1].
#pragma once

#include <string>

#include "output/noise_image.h"

namespace gabortrace::explore {

// The image's display values (clamped to [0, 1], rounded to 8 bits) as PNG bytes. Compression
// is kept low: a fast encode matters more here than a few kilobytes on a local connection.
std::string encodePng(const DisplayImage& image);

}  // namespace gabortrace::explore
