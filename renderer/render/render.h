// The render loop: samples every pixel of the window in progressive passes over 16x16
// tiles with TBB. Each sample's random numbers depend only on pixel, sample index and
// seed, and each pixel adds its samples in index order, so the image is bit-identical for
// any thread count. Cancellation (SIGINT) stops between tiles; the film then holds every
// finished sample and says how many each pixel got.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

#include "render/film.h"
#include "render/integrator.h"

namespace gabortrace {

struct RenderSettings {
    int width = 0, height = 0;  // full image
    PixelRect window;           // empty = the full image (the --crop rectangle otherwise)
    int spp = 16;
    std::uint64_t seed = 0;
    int maxDepth = 8;
    IntegratorKind integrator = IntegratorKind::Path;
    int threads = 0;  // 0 = TBB's default (all cores)
    int tileSize = 16;
    // Analytically filtered textures already integrate a Gaussian of sigma s * sigma_p around
    // each sample (s = differentialScaleForSamples(spp), ray_differentials.h). With this set,
    // the samples' own jitter is narrowed to sigma_p sqrt(1 - s^2), so jitter and footprint
    // together make exactly the pixel filter (Gaussians add in variance) and the filtered
    // texture estimates the same pixel value as supersampling: at 1 spp the sample goes
    // through the pixel centre (DESIGN 4). Silhouettes and lighting see the narrower jitter,
    // which only matters at a few samples per pixel.
    bool splitPixelFilter = false;
};

struct RenderProgress {
    std::uint64_t samplesDone = 0, samplesTotal = 0;
    std::uint64_t rays = 0;
    double seconds = 0.0;
};
// Called from worker threads after each tile; must be thread-safe and cheap.
using ProgressCallback = std::function<void(const RenderProgress&)>;

struct RenderStats {
    double seconds = 0.0;
    std::uint64_t rays = 0;
    std::uint64_t samples = 0;
    std::uint64_t invalidSamples = 0;  // non-finite values or untraceable rays, dropped
    bool cancelled = false;
};

// The first stage of the render loop (public for the benchmark): the camera rays of one
// sample index over a block of up to 4x4 pixels, each with its Gaussian filter offset and
// its sampler, traced together as one Embree packet.
struct PrimaryBlock {
    static constexpr int kSize = 16;
    int count = 0;
    int x[kSize], y[kSize];
    CameraRay rays[kSize];
    PrimaryHit hits[kSize];
    PixelSampler samplers[kSize];
};
// Pixels [x0, x1) x [y0, y1), at most 4 x 4; `jitterScale` multiplies the Gaussian filter
// offsets (0: rays through the pixel centres).
void tracePrimaryBlock(const RenderContext& ctx, int x0, int y0, int x1, int y1, int sampleIndex,
                       std::uint64_t seed, PrimaryBlock& block, float jitterScale = 1.0f);

// The factor renderImage applies to the Gaussian filter offsets: sqrt(1 - s^2) with
// splitPixelFilter, s = differentialScaleForSamples(spp); 1 without.
float jitterScale(const RenderSettings& settings);

Film renderImage(const RenderContext& ctx, const RenderSettings& settings,
                 const ProgressCallback& progress = nullptr,
                 const std::atomic<bool>* cancel = nullptr, RenderStats* stats = nullptr);

}  // namespace gabortrace
