#include "explore/raster_cache.h"

#include <chrono>

#include <fmt/core.h>

#include "output/noise_request.h"

namespace gabortrace::explore {

std::string RasterCache::key(const gabor::GaborParams& params, int width, int height,
                             const NoiseViewport& view) {
    return fmt::format("{} {}x{} {} {} {} {} {}", noiseFlagsString(params), width, height,
                       view.origin.x, view.origin.y, view.scale, view.stretch, view.filtered);
}

namespace {

template <class Entries>
std::shared_ptr<const NoiseRaster> lookUp(const Entries& entries, const std::string& key) {
    for (const auto& [k, raster] : entries) {
        if (k == key) return raster;
    }
    return nullptr;
}

}  // namespace

std::shared_ptr<const NoiseRaster> RasterCache::find(const std::string& key) {
    std::lock_guard lock(mutex_);
    auto raster = lookUp(entries_, key);
    if (raster) ++hits_;
    return raster;
}

void RasterCache::insert(const std::string& key, std::shared_ptr<const NoiseRaster> raster) {
    {
        std::lock_guard lock(mutex_);
        rendering_.erase(key);
        if (!lookUp(entries_, key)) {
            entries_.emplace_front(key, std::move(raster));
            while (entries_.size() > capacity_)
                entries_.pop_back();
        }
    }
    changed_.notify_all();
}

std::shared_ptr<const NoiseRaster> RasterCache::acquire(const std::string& key,
                                                        const std::function<bool()>& stale,
                                                        bool& claimed) {
    claimed = false;
    std::unique_lock lock(mutex_);
    for (;;) {
        if (auto raster = lookUp(entries_, key)) {
            ++hits_;
            return raster;
        }
        if (rendering_.insert(key).second) {
            ++claims_;
            claimed = true;
            return nullptr;
        }
        if (stale && stale()) return nullptr;
        changed_.wait_for(lock, std::chrono::milliseconds(5));
    }
}

void RasterCache::abandon(const std::string& key) {
    {
        std::lock_guard lock(mutex_);
        rendering_.erase(key);
    }
    changed_.notify_all();
}

std::size_t RasterCache::claims() const {
    std::lock_guard lock(mutex_);
    return claims_;
}

std::size_t RasterCache::hits() const {
    std::lock_guard lock(mutex_);
    return hits_;
}

}  // namespace gabortrace::explore
