#include "explore/raster_cache.h"

#include <fmt/core.h>

#include "output/noise_request.h"

namespace gabortrace::explore {

std::string RasterCache::key(const gabor::GaborParams& params, int width, int height,
                             const NoiseViewport& view) {
    return fmt::format("{} {}x{} {} {} {} {} {}", noiseFlagsString(params), width, height,
                       view.origin.x, view.origin.y, view.scale, view.stretch, view.filtered);
}

std::shared_ptr<const NoiseRaster> RasterCache::find(const std::string& key) {
    std::lock_guard lock(mutex_);
    for (const auto& [k, raster] : entries_) {
        if (k == key) {
            ++hits_;
            return raster;
        }
    }
    return nullptr;
}

void RasterCache::insert(const std::string& key, std::shared_ptr<const NoiseRaster> raster) {
    std::lock_guard lock(mutex_);
    for (const auto& entry : entries_) {
        if (entry.first == key) return;
    }
    entries_.emplace_front(key, std::move(raster));
    while (entries_.size() > capacity_)
        entries_.pop_back();
}

std::size_t RasterCache::hits() const {
    std::lock_guard lock(mutex_);
    return hits_;
}

}  // namespace gabortrace::explore
