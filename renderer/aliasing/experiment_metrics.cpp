#include "aliasing/experiment_metrics.h"

#include <cmath>
#include <limits>

#include "aliasing/experiment_masks.h"

namespace gabortrace {

ErrorFigures errorFigures(const ImageView& image, const ImageView& gt,
                          std::span<const std::uint8_t> region, double peak) {
    ErrorFigures f;
    f.rmse = rmse(image, gt, region);
    f.relMse = relativeMse(image, gt, region);
    // psnr() reads an MSE that is not > 0 as identical images (100 dB); an empty region is not.
    f.psnr = std::isfinite(f.rmse) ? psnr(f.rmse * f.rmse, peak)
                                   : std::numeric_limits<double>::quiet_NaN();
    f.pixels = countPixels(region);
    return f;
}

nlohmann::json numberOrNull(double value) {
    return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json figuresJson(const ErrorFigures& f) {
    return {{"rmse", numberOrNull(f.rmse)},
            {"rel_mse", numberOrNull(f.relMse)},
            {"psnr", numberOrNull(f.psnr)}};
}

nlohmann::json figuresWithPixelsJson(const ErrorFigures& f) {
    nlohmann::json j = figuresJson(f);
    j["pixels"] = f.pixels;
    return j;
}

}  // namespace gabortrace
