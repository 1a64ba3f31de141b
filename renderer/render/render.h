// The render loop: samples every pixel of the window in progressive passes over 16x16
// tiles with TBB. Each sample's random numbers depend only on pixel, sample index and
// seed, and each pixel adds its samples in index order, so the image is bit-identical for
// any thread count. Cancellation (SIGINT) stops between tiles; the film then holds every
// finished sample and says how many each pixel got.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "render/film.h"
#include "render/integrator.h"

namespace gabortrace {

// How texture lookups and the samples' jitter share the pixel filter (a Gaussian of sigma_p).
enum class FootprintMode {
    // Every sample jitters by the full filter and reads its textures with the full pixel
    // footprint, moved back to the pixel centre to first order (uv - J delta, p - dp/dxy delta,
    // delta the sample's offset from the centre). On a smooth surface every sample then reads
    // the same, exactly pixel-filtered value, at any spp; silhouettes and lighting still get
    // the jittered samples they need.
    PixelCentre,
    // Each sample reads its own hit, with the differentials scaled by s = max(1/8, 1/sqrt(spp))
    // (unfiltered noise; the footprint still picks image textures' MIP levels).
    Scaled,
    // The former split, kept for experiments: jitter sigma_p sqrt(1 - s^2) and footprint
    // s sigma_p, so that the two add up to the pixel filter in variance.
    Split,
};
std::string_view toString(FootprintMode mode);
std::optional<FootprintMode> parseFootprintMode(std::string_view name);

struct RenderSettings {
    int width = 0, height = 0;  // full image
    PixelRect window;           // empty = the full image (the --crop rectangle otherwise)
    // The job's samples per pixel: what the differentials' scale and the footprint split are
    // chosen for, whichever of them this render draws.
    int spp = 16;
    // The sample indices drawn: firstSample .. firstSample + sampleCount - 1 of every pixel
    // (sampleCount 0 = all spp), so renders of disjoint ranges together draw the job's samples.
    int firstSample = 0, sampleCount = 0;
    std::uint64_t seed = 0;
    int maxDepth = 8;
    IntegratorKind integrator = IntegratorKind::Path;
    int threads = 0;  // 0 = TBB's default (all cores)
    int tileSize = 16;
    SamplerKind sampler = SamplerKind::Sobol;
    // How analytically filtered textures and the samples' jitter share the pixel filter
    // (docs/sampling.md): by default every sample reads its textures at the pixel centre.
    FootprintMode footprint = FootprintMode::PixelCentre;
    // Largest RGB component a sample's direct / indirect light may have (0 = no clamp); see
    // RenderContext. Biased, off by default; Cycles' defaults are 0 and 10.
    float clampDirect = 0.0f, clampIndirect = 0.0f;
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
// FootprintMode::Split, s = differentialScaleForSamples(spp); 1 otherwise.
float jitterScale(const RenderSettings& settings);

// What the EXR header records of the pixel filter and how the samples share it.
std::string describePixelFilter(const RenderSettings& settings);

Film renderImage(const RenderContext& ctx, const RenderSettings& settings,
                 const ProgressCallback& progress = nullptr,
                 const std::atomic<bool>* cancel = nullptr, RenderStats* stats = nullptr);

}  // namespace gabortrace
