#include "explore/lookdev.h"

#include <algorithm>
#include <exception>
#include <thread>

#include "output/render_output.h"
#include "render/prepared_scene.h"
#include "render/render.h"
#include "scene/overlay.h"

namespace gabortrace::explore {

LookDev::LookDev(LookDevScene base, int width, int height, int maxSpp)
    : base_(std::move(base)), width_(width), height_(height), maxSpp_(std::max(maxSpp, 1)) {
    worker_ = std::thread([this] { run(); });
}

LookDev::~LookDev() {
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
        cancel_ = true;
    }
    changed_.notify_all();
    worker_.join();
}

std::optional<LookDevFrame> LookDev::frame(const std::string& overlayJson, int haveSpp,
                                           std::chrono::milliseconds wait,
                                           const std::function<bool()>& superseded) {
    std::unique_lock lock(mutex_);
    if (job_ == 0 || overlayJson != overlay_) {
        overlay_ = overlayJson;
        ++job_;
        changedAt_ = std::chrono::steady_clock::now();
        cancel_ = true;  // the render in progress stops at its next tile
        changed_.notify_all();
    }
    const std::uint64_t job = job_;
    const auto deadline = std::chrono::steady_clock::now() + wait;
    auto ready = [&] {
        return latest_ && latest_->job == job &&
               (latest_->spp > haveSpp || latest_->done || !latest_->error.empty());
    };
    // Wakes in short steps to notice a superseding request on this channel.
    while (!ready()) {
        if (quit_ || job_ != job || (superseded && superseded())) return std::nullopt;
        if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
        published_.wait_for(lock, std::chrono::milliseconds(20));
    }
    return latest_;
}

void LookDev::abandon() {
    {
        std::lock_guard lock(mutex_);
        overlay_.clear();  // the next frame() is a new job, whatever its overlay
        cancel_ = true;
    }
    changed_.notify_all();
}

void LookDev::setBusyCheck(std::function<bool()> busy) {
    std::lock_guard lock(mutex_);
    busy_ = std::move(busy);
}

void LookDev::publish(LookDevFrame frame) {
    {
        std::lock_guard lock(mutex_);
        latest_ = std::move(frame);
    }
    published_.notify_all();
}

void LookDev::run() {
    std::uint64_t done = 0;
    for (;;) {
        std::string overlay;
        std::uint64_t job = 0;
        std::chrono::steady_clock::time_point changed;
        {
            std::unique_lock lock(mutex_);
            // An abandoned job (empty overlay) waits for the next frame() to name one.
            changed_.wait(lock, [&] { return quit_ || (job_ != done && !overlay_.empty()); });
            if (quit_) return;
            overlay = overlay_;
            job = job_;
            changed = changedAt_;
            cancel_ = false;
        }
        renderJob(overlay, job, changed);
        done = job;
    }
}

void LookDev::renderJob(const std::string& overlayText, std::uint64_t job,
                        std::chrono::steady_clock::time_point changed) {
    LookDevFrame frame;
    frame.job = job;
    try {
        Scene scene = base_.scene;
        NoiseOverlay::parse(overlayText, "overlay").apply(scene);
        PreparedScene prepared(scene, base_.environment, base_.camera, width_, height_);
        const RenderContext ctx = prepared.context();

        RenderSettings settings;
        settings.width = width_;
        settings.height = height_;
        settings.spp = maxSpp_;
        settings.maxDepth = 4;  // a preview: a few bounces show the material
        const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
        const std::size_t nc = Film::channelNames().size();
        std::vector<double> sum(pixels * 3, 0.0);
        int spp = 0;
        // 1 sample, then doubling: the first frame comes fast, later ones cost about as much
        // as everything before them, so the image refines at a steady visible rate.
        // Called under the lock, so that setBusyCheck(nullptr) (from the API's destructor)
        // waits for a call in progress and no call outlives what the check refers to.
        auto busy = [this] {
            std::lock_guard lock(mutex_);
            return busy_ && busy_();
        };
        while (spp < maxSpp_) {
            while (spp > 0 && busy() && !cancel_) {
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
            }
            if (cancel_) return;
            const int count = std::min(std::max(spp, 1), maxSpp_ - spp);
            settings.firstSample = spp;
            settings.sampleCount = count;
            RenderStats stats;
            const Film film = renderImage(ctx, settings, nullptr, &cancel_, &stats);
            if (stats.cancelled || cancel_) return;  // a newer job is waiting
            const std::vector<float> layers = film.resolve();
            for (std::size_t i = 0; i < pixels; ++i) {
                for (int c = 0; c < 3; ++c)
                    sum[3 * i + c] += double(layers[i * nc + c]) * count;
            }
            spp += count;
            std::vector<float> rgb(pixels * 3);
            for (std::size_t i = 0; i < rgb.size(); ++i)
                rgb[i] = static_cast<float>(sum[i] / spp);
            applyDisplayTransform(rgb, width_, height_);
            frame.image.width = width_;
            frame.image.height = height_;
            frame.image.channels = 3;
            frame.image.pixels = std::move(rgb);
            frame.spp = spp;
            frame.done = spp >= maxSpp_;
            if (spp == count) {
                frame.firstFrameMs = std::chrono::duration<double, std::milli>(
                                         std::chrono::steady_clock::now() - changed)
                                         .count();
            }
            publish(frame);
        }
    } catch (const std::exception& e) {
        frame.error = e.what();
        frame.done = true;
        publish(frame);
    }
}

}  // namespace gabortrace::explore
