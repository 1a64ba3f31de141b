// The C++ figures of the aliasing experiments: an image's RMSE, relative MSE and PSNR against
// the ground truth over a region of pixels, as results.json and the manifest's cxx_metrics
// record them (a figure that is not a number is written as null).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <nlohmann/json.hpp>

#include "output/image_metrics.h"

namespace gabortrace {

struct ErrorFigures {
    double rmse = 0.0;       // NaN when the region is empty
    double relMse = 0.0;     // relativeMse
    double psnr = 0.0;       // against `peak`; NaN when rmse is
    std::size_t pixels = 0;  // the region's size
};

ErrorFigures errorFigures(const ImageView& image, const ImageView& groundTruth,
                          std::span<const std::uint8_t> region, double peak);

// The value, or null when it is not finite (JSON has no NaN or infinity).
nlohmann::json numberOrNull(double value);

// {"rmse", "rel_mse", "psnr"}: the manifest's cxx_metrics entry.
nlohmann::json figuresJson(const ErrorFigures& figures);
// The same with "pixels": results.json's per-region entry.
nlohmann::json figuresWithPixelsJson(const ErrorFigures& figures);

}  // namespace gabortrace
