#include "render/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/core.h>

namespace gabortrace {
namespace {

std::string rate(double perSecond, const char* unit) {
    if (perSecond >= 1e6) return fmt::format("{:.2f} M{}/s", perSecond / 1e6, unit);
    if (perSecond >= 1e3) return fmt::format("{:.1f} k{}/s", perSecond / 1e3, unit);
    return fmt::format("{:.0f} {}/s", perSecond, unit);
}

std::string clock(double s) {
    const long t = std::lround(std::max(0.0, s));
    if (t >= 3600) return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
    return fmt::format("{}:{:02}", t / 60, t % 60);
}

}  // namespace

ProgressBar::ProgressBar(bool enabled, std::FILE* out)
    : enabled_(enabled), out_(out), tty_(out && ::isatty(::fileno(out))) {}

std::string ProgressBar::format(const RenderProgress& p, int barWidth) {
    const double f = p.samplesTotal ? static_cast<double>(p.samplesDone) / p.samplesTotal : 1.0;
    const int filled = static_cast<int>(f * barWidth);
    std::string bar(static_cast<std::size_t>(filled), '=');
    if (filled < barWidth) bar += '>';
    bar.resize(static_cast<std::size_t>(barWidth), ' ');
    const double s = std::max(p.seconds, 1e-9);
    const std::string eta = f > 0.0 ? clock(s * (1.0 - f) / f) : "?";
    return fmt::format("[{}] {:5.1f}%  {}  {}  ETA {}", bar, 100.0 * f, rate(p.rays / s, "rays"),
                       rate(p.samplesDone / s, "samples"), eta);
}

void ProgressBar::update(const RenderProgress& p) {
    if (!enabled_ || !out_) return;
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;  // another thread is drawing; skip this update
    const auto now = std::chrono::steady_clock::now();
    if (tty_) {
        if (drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
        std::fputs(("\r" + format(p, 30) + "   ").c_str(), out_);
        std::fflush(out_);
        drawn_ = true;
    } else {
        const int tenth =
            p.samplesTotal ? static_cast<int>(10 * p.samplesDone / p.samplesTotal) : 10;
        if (tenth == lastTenth_) return;
        lastTenth_ = tenth;
        std::fputs((format(p, 30) + "\n").c_str(), out_);
    }
    last_ = now;
}

void ProgressBar::finish(const RenderStats& stats) {
    if (!enabled_ || !out_) return;
    std::lock_guard lock(mutex_);
    const double s = std::max(stats.seconds, 1e-9);
    const std::string line =
        fmt::format("{} in {}: {} ({}), {}", stats.cancelled ? "interrupted" : "rendered",
                    clock(stats.seconds), rate(stats.rays / s, "rays"),
                    rate(stats.samples / s, "samples"), fmt::format("{} samples", stats.samples));
    std::fputs(
        ((tty_ && drawn_ ? "\r" : "") + line + std::string(tty_ ? 30 : 0, ' ') + "\n").c_str(),
        out_);
    std::fflush(out_);
}

}  // namespace gabortrace
