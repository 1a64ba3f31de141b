#include "render/render.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "geometry/ray_differentials.h"
#include "sampling/normal_quantile.h"

namespace gabortrace {

void tracePrimaryBlock(const RenderContext& ctx, int x0, int y0, int x1, int y1, int sampleIndex,
                       std::uint64_t seed, PrimaryBlock& block, float jitterScale) {
    bool active[PrimaryBlock::kSize] = {};
    // Zeroed so that lanes past the block's pixels hold defined values (Embree ignores them).
    glm::vec3 origins[PrimaryBlock::kSize]{}, directions[PrimaryBlock::kSize]{};
    float tMin[PrimaryBlock::kSize]{};
    std::uint64_t keys[PrimaryBlock::kSize]{};
    RayHit hits[PrimaryBlock::kSize];
    bool hit[PrimaryBlock::kSize];
    int n = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x, ++n) {
            PixelSampler& sampler = block.samplers[n];
            sampler = PixelSampler(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y),
                                   static_cast<std::uint32_t>(sampleIndex), seed, ctx.sampler);
            sampler.setDimension(PixelSampler::kFilmDimension);
            const glm::vec2 offset =
                squareToSeparableGaussian(sampler.next2D()) * (kPixelFilterSigma * jitterScale);
            block.x[n] = x;
            block.y[n] = y;
            block.rays[n] = ctx.camera.generateRay({x + 0.5f + offset.x, y + 0.5f + offset.y});
            block.rays[n].pixelOffset = offset;
            block.rays[n].filmPosition = {x + 0.5f + offset.x, y + 0.5f + offset.y};
            // The alpha key the path integrator draws for its camera ray (vertex 0).
            PixelSampler probe = sampler;
            probe.startVertex(0);
            keys[n] = probe.nextBits();
            active[n] = true;
            origins[n] = block.rays[n].origin;
            directions[n] = block.rays[n].direction;
            tMin[n] = block.rays[n].tMin;
        }
    }
    block.count = n;
    ctx.embree.intersect16(active, origins, directions, tMin, keys, hits, hit);
    for (int k = 0; k < n; ++k) {
        block.hits[k].hit = hit[k];
        block.hits[k].rayHit = hits[k];
    }
}

std::string_view toString(FootprintMode mode) {
    switch (mode) {
        case FootprintMode::PixelCentre:
            return "centre";
        case FootprintMode::Scaled:
            return "scaled";
        case FootprintMode::Split:
            return "split";
    }
    return "centre";
}

std::optional<FootprintMode> parseFootprintMode(std::string_view name) {
    if (name == "centre") return FootprintMode::PixelCentre;
    if (name == "scaled") return FootprintMode::Scaled;
    if (name == "split") return FootprintMode::Split;
    return std::nullopt;
}

float jitterScale(const RenderSettings& settings) {
    if (settings.footprint != FootprintMode::Split) return 1.0f;
    const float s = differentialScaleForSamples(settings.spp);
    return std::sqrt(std::max(0.0f, 1.0f - s * s));
}

std::string describePixelFilter(const RenderSettings& settings) {
    switch (settings.footprint) {
        case FootprintMode::PixelCentre:
            return "gaussian sigma 0.5 px (samples jittered by it; filtered textures read with "
                   "the whole pixel footprint at the pixel centre)";
        case FootprintMode::Scaled:
            return "gaussian sigma 0.5 px";
        case FootprintMode::Split: {
            char text[160];
            std::snprintf(text, sizeof text,
                          "gaussian sigma 0.5 px (sample jitter sigma %.3f px, the rest in the "
                          "textures' analytic footprint)",
                          kPixelFilterSigma * jitterScale(settings));
            return text;
        }
    }
    return "gaussian sigma 0.5 px";
}

Film renderImage(const RenderContext& context, const RenderSettings& settings,
                 const ProgressCallback& progress, const std::atomic<bool>* cancel,
                 RenderStats* stats) {
    RenderContext ctx = context;
    // At the pixel centre the textures integrate the whole pixel filter themselves; point-
    // sampled (unfiltered) noise must stay at each sample's own hit instead.
    const bool centre = settings.footprint == FootprintMode::PixelCentre &&
                        ctx.materials.options().textureFilter == TextureFilter::Analytic;
    ctx.differentialScale = centre ? 1.0f : differentialScaleForSamples(settings.spp);
    ctx.centreTextureLookups = centre;
    ctx.sampler = settings.sampler;
    ctx.clampDirect = settings.clampDirect;
    ctx.clampIndirect = settings.clampIndirect;
    const float jitter = jitterScale(settings);
    const int firstSample = settings.firstSample;
    const int endSample = firstSample + (settings.sampleCount > 0 ? settings.sampleCount
                                                                  : settings.spp - firstSample);
    if (settings.width <= 0 || settings.height <= 0 || settings.spp <= 0 ||
        settings.tileSize <= 0 || firstSample < 0 || settings.sampleCount < 0 ||
        endSample > settings.spp || endSample <= firstSample) {
        throw std::invalid_argument("renderImage: bad settings");
    }
    PixelRect window = settings.window;
    if (window.empty()) window = {0, 0, settings.width, settings.height};
    Film film(settings.width, settings.height, window);

    const int ts = settings.tileSize;
    const int tilesX = (window.width() + ts - 1) / ts;
    const int tilesY = (window.height() + ts - 1) / ts;
    const int tiles = tilesX * tilesY;
    const std::uint64_t total = static_cast<std::uint64_t>(window.width()) * window.height() *
                                static_cast<std::uint64_t>(endSample - firstSample);

    std::atomic<std::uint64_t> samplesDone{0}, rays{0};
    std::atomic<bool> stopped{false};
    const auto t0 = std::chrono::steady_clock::now();
    auto seconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };

    auto renderTile = [&](int tile, int s0, int s1) {
        if (cancel && cancel->load(std::memory_order_relaxed)) {
            stopped.store(true, std::memory_order_relaxed);
            return;
        }
        const int x0 = window.x0 + (tile % tilesX) * ts, y0 = window.y0 + (tile / tilesX) * ts;
        const int x1 = std::min(x0 + ts, window.x1), y1 = std::min(y0 + ts, window.y1);
        std::uint64_t tileRays = 0;
        PrimaryBlock block;
        // Sample index outermost: each pixel still adds its samples in index order, and the
        // camera rays of a 4x4 block go to Embree as one coherent packet.
        for (int s = s0; s < s1; ++s) {
            for (int by = y0; by < y1; by += 4) {
                for (int bx = x0; bx < x1; bx += 4) {
                    tracePrimaryBlock(ctx, bx, by, std::min(bx + 4, x1), std::min(by + 4, y1), s,
                                      settings.seed, block, jitter);
                    for (int k = 0; k < block.count; ++k) {
                        const SampleResult r =
                            traceSample(ctx, settings.integrator, settings.maxDepth, block.rays[k],
                                        block.samplers[k], &block.hits[k]);
                        tileRays += r.rays;
                        film.add(block.x[k], block.y[k], r);
                    }
                }
            }
        }
        const std::uint64_t n = static_cast<std::uint64_t>(x1 - x0) * (y1 - y0) * (s1 - s0);
        const std::uint64_t done = samplesDone.fetch_add(n, std::memory_order_relaxed) + n;
        const std::uint64_t raysNow =
            rays.fetch_add(tileRays, std::memory_order_relaxed) + tileRays;
        if (progress) progress({done, total, raysNow, seconds()});
    };

    // Progressive passes (1, 1, 2, 4, ... up to 16 samples per pixel each), so an
    // interrupted render has every pixel sampled about equally.
    std::vector<std::pair<int, int>> passes;
    for (int start = firstSample, size = 1; start < endSample;) {
        const int end = std::min(endSample, start + size);
        passes.emplace_back(start, end);
        if (start > firstSample) size = std::min(size * 2, 16);
        start = end;
    }
    // Work items (pass, tile) are handed out in pass-major order from one counter. Passes
    // are not separated by barriers: a tile's next pass only waits for that tile's previous
    // pass (its pixels must add samples in index order), so a thread that loses its core for
    // a while holds up one tile, not the whole image.
    const std::size_t items = passes.size() * static_cast<std::size_t>(tiles);
    std::atomic<std::size_t> next{0};
    std::vector<std::atomic<int>> passesDone(static_cast<std::size_t>(tiles));
    for (auto& d : passesDone)
        d.store(0, std::memory_order_relaxed);
    auto worker = [&] {
        for (;;) {
            const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
            if (i >= items) return;
            const int pass = static_cast<int>(i / tiles), tile = static_cast<int>(i % tiles);
            // The previous pass of this tile was handed out earlier, so its owner is running
            // and finishes without waiting on us: no deadlock.
            while (passesDone[tile].load(std::memory_order_acquire) < pass)
                std::this_thread::yield();
            renderTile(tile, passes[pass].first, passes[pass].second);
            passesDone[tile].store(pass + 1, std::memory_order_release);
        }
    };
    auto run = [&] {
        const int workers = std::max(1, tbb::this_task_arena::max_concurrency());
        tbb::parallel_for(
            0, workers, [&](int) { worker(); }, tbb::simple_partitioner());
    };
    if (settings.threads > 0) {
        tbb::task_arena arena(settings.threads);
        arena.execute(run);
    } else {
        run();
    }

    if (stats) {
        stats->seconds = seconds();
        stats->rays = rays.load();
        stats->samples = samplesDone.load();
        stats->invalidSamples = film.invalidSamples();
        stats->cancelled = samplesDone.load() < total;
    }
    return film;
}

}  // namespace gabortrace
