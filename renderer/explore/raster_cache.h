// The last few noise rasters the API rendered, by everything that determines their values, so
// that the spectrum the page asks for right after the noise (same parameters, same view) costs
// an FFT and not a second evaluation of 512 x 512 noise values.
#pragma once

#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "gabor/params.h"
#include "output/noise_image.h"

namespace gabortrace::explore {

class RasterCache {
public:
    explicit RasterCache(std::size_t capacity) : capacity_(capacity) {}

    // Exact: every parameter and the viewport, in round-trip decimal.
    static std::string key(const gabor::GaborParams& params, int width, int height,
                           const NoiseViewport& view);

    std::shared_ptr<const NoiseRaster> find(const std::string& key);
    void insert(const std::string& key, std::shared_ptr<const NoiseRaster> raster);

    std::size_t hits() const;

private:
    const std::size_t capacity_;
    mutable std::mutex mutex_;
    std::deque<std::pair<std::string, std::shared_ptr<const NoiseRaster>>>
        entries_;  // newest first
    std::size_t hits_ = 0;
};

}  // namespace gabortrace::explore
