// The last few noise rasters the API rendered, by everything that determines their values, so
// that the spectrum the page asks for beside the noise (same parameters, same view) costs an
// FFT and not a second evaluation of 512 x 512 noise values. A raster being rendered is
// claimed, so that a request for it at the same time waits for it instead of rendering it too.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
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

    // The cached raster; or, when no one renders it, null with `claimed` set: the caller renders
    // it and then calls insert() or abandon(); or, while another caller renders it, waits for
    // that (polling `stale` every few milliseconds: null, not claimed, once it returns true).
    std::shared_ptr<const NoiseRaster> acquire(const std::string& key,
                                               const std::function<bool()>& stale, bool& claimed);
    // The claimed render stopped without a raster: one waiter claims it in turn.
    void abandon(const std::string& key);

    std::size_t hits() const;
    std::size_t claims() const;  // renders handed out by acquire()

private:
    const std::size_t capacity_;
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<std::pair<std::string, std::shared_ptr<const NoiseRaster>>>
        entries_;  // newest first
    std::set<std::string> rendering_;
    std::size_t hits_ = 0, claims_ = 0;
};

}  // namespace gabortrace::explore
