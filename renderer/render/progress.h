// The render progress bar on stderr: done fraction, ray and sample rates, ETA. Updates
// come from worker threads; they are throttled and serialised here. On a terminal the
// bar redraws in place; otherwise a line is printed every tenth of the way.
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>

#include "render/render.h"

namespace gabortrace {

class ProgressBar {
public:
    explicit ProgressBar(bool enabled, std::FILE* out = stderr);

    void update(const RenderProgress& p);   // thread-safe
    void finish(const RenderStats& stats);  // the final line

    static std::string format(const RenderProgress& p, int barWidth);

private:
    bool enabled_;
    std::FILE* out_;
    bool tty_;
    std::mutex mutex_;
    std::chrono::steady_clock::time_point last_{};
    int lastTenth_ = -1;
    bool drawn_ = false;
};

}  // namespace gabortrace
