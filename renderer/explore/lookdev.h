// The explorer's look-dev preview: a progressive render (320x180 by default, filtered noise) of
// a scene with the page's noise put on one material slot through an overlay, exactly as
// `gabortrace render --overlay` would. A worker thread renders 1 sample per pixel first, then
// keeps adding samples while nothing changes; a new overlay cancels the render in progress
// (between tiles) and starts again.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "geometry/camera.h"
#include "output/noise_image.h"
#include "render/environment.h"
#include "scene/scene.h"

namespace gabortrace::explore {

struct LookDevScene {
    Scene scene;
    std::optional<Environment> environment;  // none = PreparedScene's choice
    Camera camera;
    std::string label;  // the scene as the user named it, for command lines ("" = default)
};

struct LookDevFrame {
    DisplayImage image;       // sRGB display values through the OCIO view, RGB
    int spp = 0;              // samples per pixel in it
    bool done = false;        // reached the sample cap: no further frames
    std::uint64_t job = 0;    // which overlay it belongs to (increases on every change)
    double firstFrameMs = 0;  // from the change to the first frame of this job
    std::string error;        // the overlay could not be applied (the message names the field)
};

class LookDev {
public:
    LookDev(LookDevScene base, int width, int height, int maxSpp);
    ~LookDev();
    LookDev(const LookDev&) = delete;
    LookDev& operator=(const LookDev&) = delete;

    // Renders for `overlayJson` (restarting when it differs from the current job's) and returns
    // the first frame of this job with more than `haveSpp` samples, or the latest one when the
    // job is done; waits at most `wait`. Empty when it timed out, or when `superseded` returns
    // true while waiting.
    std::optional<LookDevFrame> frame(const std::string& overlayJson, int haveSpp,
                                      std::chrono::milliseconds wait,
                                      const std::function<bool()>& superseded);

    // Stops the render in progress (at its next tile) and leaves the worker idle until the next
    // frame() call, which starts over even for the same overlay: the page has left the
    // settings the render was for, and the cores are wanted for the views of the new ones.
    void abandon();

    // While `busy` returns true (noise renders running), refinement passes wait: the preview
    // refines while the explorer is otherwise idle. The first frame of a job never waits.
    void setBusyCheck(std::function<bool()> busy);

    const Scene& scene() const { return base_.scene; }
    const std::string& label() const { return base_.label; }
    int width() const { return width_; }
    int height() const { return height_; }
    int maxSpp() const { return maxSpp_; }

private:
    void run();
    void renderJob(const std::string& overlay, std::uint64_t job,
                   std::chrono::steady_clock::time_point changed);
    void publish(LookDevFrame frame);

    const LookDevScene base_;
    const int width_, height_, maxSpp_;

    std::mutex mutex_;
    std::condition_variable changed_, published_;
    std::string overlay_;
    std::uint64_t job_ = 0;
    std::chrono::steady_clock::time_point changedAt_;
    bool quit_ = false;
    std::atomic<bool> cancel_{false};
    std::optional<LookDevFrame> latest_;
    std::function<bool()> busy_;
    std::thread worker_;
};

}  // namespace gabortrace::explore
