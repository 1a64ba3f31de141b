// Ray-tracing throughput of the renderer on the default scene (scenes/default.gltf):
//  - primary rays through the renderer's own path (camera ray with filter offset, the
//    EmbreeScene query with its context, and the surface hit record), against a bare
//    rtcIntersect1 loop over the same precomputed rays, and against rtcIntersect16 packets
//    of 4x4 pixel blocks;
//  - path tracing (camera, extension and shadow rays) at 1 and 2 threads;
//  - flattened against instanced BVHs on a scene of many copies of one mesh;
//  - the Gabor noise textures: one lookup (MaterialSystem::evaluate, and NoiseTexture alone)
//    at the default scene's real first hits with their ray-differential Jacobians, filtered
//    against unfiltered, and the render of the default scene in each --texture-filter mode.
// Figures and command lines: docs/performance.md, section "Renderer performance".
#include <embree3/rtcore.h>

#include <tbb/task_arena.h>

#include <atomic>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "geometry/camera.h"
#include "geometry/ray_differentials.h"
#include "render/prepared_scene.h"
#include "render/render.h"
#include "sampling/normal_quantile.h"
#include "sampling/sampler.h"
#include "sampling/sampling.h"
#include "scene/gltf_loader.h"
#include "scene/resources.h"

namespace {

using namespace gabortrace;

constexpr int kWidth = 480, kHeight = 270;
constexpr float kInf = std::numeric_limits<float>::infinity();

struct DefaultScene {
    Scene scene;
    Camera camera;
    std::unique_ptr<PreparedScene> prepared;
    std::vector<CameraRay> rays;  // one per pixel, sample 0, filter offset included

    DefaultScene() {
        const auto path = scenesDirectory() / "default.gltf";
        scene = loadGltf(path);
        camera = selectCamera(scene, "", static_cast<float>(kWidth) / kHeight);
        prepared = std::make_unique<PreparedScene>(
            scene, Environment::fromFile(scenesDirectory() / "sky.hdr"), camera, kWidth, kHeight);
        for (int y = 0; y < kHeight; ++y) {
            for (int x = 0; x < kWidth; ++x)
                rays.push_back(cameraRay(x, y, 0));
        }
    }
    CameraRay cameraRay(int x, int y, int s) const {
        PixelSampler sampler(x, y, s, 0);
        sampler.setDimension(PixelSampler::kFilmDimension);
        const glm::vec2 o = squareToSeparableGaussian(sampler.next2D()) * 0.5f;
        return prepared->camera().generateRay({x + 0.5f + o.x, y + 0.5f + o.y});
    }
};

DefaultScene& defaultScene() {
    static DefaultScene s;
    return s;
}

// The renderer's own primary-ray stage (render.cpp's tracePrimaryBlock: samplers, Gaussian
// filter offsets, camera rays, one Embree packet per 4x4 block, RayHit records), with or
// without reconstructing the SurfacePoint of each hit (shading's first step).
void BM_PrimaryRenderer(benchmark::State& state) {
    DefaultScene& d = defaultScene();
    const RenderContext ctx = d.prepared->context();
    const bool surface = state.range(0) != 0;
    std::size_t hits = 0;
    int s = 0;
    PrimaryBlock block;
    for (auto _ : state) {
        for (int by = 0; by < kHeight; by += 4) {
            for (int bx = 0; bx < kWidth; bx += 4) {
                tracePrimaryBlock(ctx, bx, by, std::min(bx + 4, kWidth), std::min(by + 4, kHeight),
                                  s, 0, block);
                for (int k = 0; k < block.count; ++k) {
                    if (!block.hits[k].hit) continue;
                    ++hits;
                    if (surface) {
                        const SurfacePoint sp =
                            ctx.geometry.at(block.hits[k].rayHit, block.rays[k].direction);
                        benchmark::DoNotOptimize(sp);
                    }
                }
                benchmark::DoNotOptimize(block);
            }
        }
        ++s;
    }
    state.counters["rays/s"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * kWidth * kHeight, benchmark::Counter::kIsRate);
    state.counters["hit%"] =
        100.0 * hits / (static_cast<double>(state.iterations()) * kWidth * kHeight);
}

// The renderer's single-ray query (EmbreeScene::intersect, as bounces use it) on camera
// rays generated per pixel, for comparison with the packet stage.
void BM_PrimaryRendererSingle(benchmark::State& state) {
    DefaultScene& d = defaultScene();
    const RenderContext ctx = d.prepared->context();
    std::size_t hits = 0;
    int s = 0;
    for (auto _ : state) {
        for (int y = 0; y < kHeight; ++y) {
            for (int x = 0; x < kWidth; ++x) {
                const CameraRay ray = d.cameraRay(x, y, s);
                RayHit hit;
                hits += ctx.embree.intersect(ray.origin, ray.direction, ray.tMin, kInf, 0, hit);
                benchmark::DoNotOptimize(hit);
            }
        }
        ++s;
    }
    state.counters["rays/s"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * kWidth * kHeight, benchmark::Counter::kIsRate);
}

// The same rays, precomputed, through a bare rtcIntersect1 loop.
void BM_PrimaryBareIntersect1(benchmark::State& state) {
    DefaultScene& d = defaultScene();
    RTCScene scene = d.prepared->embree().handle();
    std::size_t hits = 0;
    for (auto _ : state) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        for (const CameraRay& r : d.rays) {
            RTCRayHit rh;
            setRtcRayHit(rh, r.origin, r.direction, r.tMin, kInf);
            rtcIntersect1(scene, &ctx, &rh);
            hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
    }
    benchmark::DoNotOptimize(hits);
    state.counters["rays/s"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * d.rays.size(), benchmark::Counter::kIsRate);
}

// The same rays in packets of 16 (4 x 4 pixel blocks: the most coherent grouping).
void BM_PrimaryBareIntersect16(benchmark::State& state) {
    DefaultScene& d = defaultScene();
    RTCScene scene = d.prepared->embree().handle();
    std::size_t hits = 0;
    for (auto _ : state) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        for (int by = 0; by < kHeight; by += 4) {
            for (int bx = 0; bx < kWidth; bx += 4) {
                alignas(64) RTCRayHit16 rh;
                alignas(64) int valid[16];
                for (int k = 0; k < 16; ++k) {
                    const int x = bx + (k & 3), y = by + (k >> 2);
                    valid[k] = (x < kWidth && y < kHeight) ? -1 : 0;
                    const CameraRay& r =
                        d.rays[static_cast<std::size_t>(std::min(y, kHeight - 1)) * kWidth +
                               std::min(x, kWidth - 1)];
                    setRtcRayHit16(rh, k, r.origin, r.direction, r.tMin, kInf, 0);
                }
                rtcIntersect16(valid, scene, &ctx, &rh);
                for (int k = 0; k < 16; ++k)
                    hits += valid[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
            }
        }
    }
    benchmark::DoNotOptimize(hits);
    state.counters["rays/s"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * d.rays.size(), benchmark::Counter::kIsRate);
}

// Incoherent rays (what bounces trace): from the first hits of the camera rays, in
// cosine-distributed directions about +Y, single queries against packets of 16.
struct BounceRays {
    std::vector<glm::vec3> origins, directions;
    BounceRays() {
        DefaultScene& d = defaultScene();
        const EmbreeScene& bvh = d.prepared->embree();
        for (std::size_t i = 0; i < d.rays.size(); ++i) {
            RayHit hit;
            if (!bvh.intersect(d.rays[i].origin, d.rays[i].direction, d.rays[i].tMin, kInf, 0, hit))
                continue;
            PixelSampler rng(static_cast<std::uint32_t>(i), 0, 0, 5);
            const glm::vec3 c = squareToCosineHemisphere(rng.next2D());
            origins.push_back(d.rays[i].origin + d.rays[i].direction * hit.t * 0.9999f +
                              glm::vec3(0, 1e-3f, 0));
            directions.push_back({c.x, c.z, c.y});
        }
    }
};

void BM_BounceIntersect1(benchmark::State& state) {
    static BounceRays b;
    const EmbreeScene& bvh = defaultScene().prepared->embree();
    std::size_t hits = 0;
    for (auto _ : state) {
        for (std::size_t i = 0; i < b.origins.size(); ++i) {
            RayHit hit;
            hits += bvh.intersect(b.origins[i], b.directions[i], 0.0f, kInf, 0, hit);
        }
    }
    benchmark::DoNotOptimize(hits);
    state.counters["rays/s"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * b.origins.size(), benchmark::Counter::kIsRate);
}

void BM_BounceIntersect16(benchmark::State& state) {
    static BounceRays b;
    const EmbreeScene& bvh = defaultScene().prepared->embree();
    std::size_t hits = 0;
    bool active[16], hit[16];
    float tMin[16] = {};
    std::uint64_t keys[16] = {};
    RayHit rh[16];
    for (auto _ : state) {
        for (std::size_t i = 0; i < b.origins.size(); i += 16) {
            const std::size_t n = std::min<std::size_t>(16, b.origins.size() - i);
            for (std::size_t k = 0; k < 16; ++k)
                active[k] = k < n;
            bvh.intersect16(active, &b.origins[i], &b.directions[i], tMin, keys, rh, hit);
            for (std::size_t k = 0; k < n; ++k)
                hits += hit[k];
        }
    }
    benchmark::DoNotOptimize(hits);
    state.counters["rays/s"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * b.origins.size(), benchmark::Counter::kIsRate);
}

// Full path tracing of the default scene: every ray counted (camera, bounce and shadow).
void BM_PathTrace(benchmark::State& state) {
    DefaultScene& d = defaultScene();
    RenderSettings settings;
    settings.width = kWidth;
    settings.height = kHeight;
    settings.spp = 4;
    settings.maxDepth = 8;
    settings.threads = static_cast<int>(state.range(0));
    std::uint64_t rays = 0, samples = 0;
    std::uint64_t seed = 0;
    // Tiles finished by each worker: shows whether the threads really ran side by side.
    std::vector<std::atomic<std::uint64_t>> tiles(16);
    const ProgressCallback countTiles = [&tiles](const RenderProgress&) {
        const int t = tbb::this_task_arena::current_thread_index();
        if (t >= 0 && t < 16) tiles[t].fetch_add(1, std::memory_order_relaxed);
    };
    for (auto _ : state) {
        settings.seed = seed++;
        RenderStats stats;
        renderImage(d.prepared->context(), settings, countTiles, nullptr, &stats);
        rays += stats.rays;
        samples += stats.samples;
    }
    std::uint64_t total = 0, least = ~0ull;
    for (int t = 0; t < settings.threads; ++t) {
        total += tiles[t].load();
        least = std::min<std::uint64_t>(least, tiles[t].load());
    }
    state.counters["leastThreadShare%"] = total ? 100.0 * least / total : 0.0;
    state.counters["rays/s"] =
        benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
    state.counters["samples/s"] =
        benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
    state.counters["rays/sample"] = static_cast<double>(rays) / static_cast<double>(samples);
}

// The default scene prepared once per --texture-filter mode (materials built with it), and
// the first hits of its sample-0 camera rays that read a noise texture, each with the uv
// Jacobians the renderer gives it at 1 spp (ray differentials at scale 1).
struct NoiseHits {
    std::unique_ptr<PreparedScene> prepared[2];  // TextureFilter::None, Analytic
    std::vector<SurfacePoint> points;
    std::vector<int> noise;  // the noise each point's base colour or roughness reads
    NoiseHits() {
        DefaultScene& d = defaultScene();
        for (int f = 0; f < 2; ++f) {
            MaterialOptions m;
            m.textureFilter = f ? TextureFilter::Analytic : TextureFilter::None;
            prepared[f] = std::make_unique<PreparedScene>(
                d.scene, Environment::fromFile(scenesDirectory() / "sky.hdr"), d.camera, kWidth,
                kHeight, EmbreeOptions{}, m);
        }
        const RenderContext ctx = prepared[0]->context();
        for (int y = 0; y < kHeight; ++y) {
            for (int x = 0; x < kWidth; ++x) {
                const CameraRay& r = d.rays[static_cast<std::size_t>(y) * kWidth + x];
                RayHit hit;
                if (!ctx.embree.intersect(r.origin, r.direction, r.tMin, kInf, 0, hit)) continue;
                SurfacePoint sp = ctx.geometry.at(hit, r.direction);
                const Material& m = ctx.materials.material(sp.material);
                const int n = m.baseColorTexture.noise >= 0 ? m.baseColorTexture.noise
                                                            : m.metallicRoughnessTexture.noise;
                if (n < 0) continue;
                const RayDifferential rd{r.origin, r.direction, r.dOdx, r.dOdy, r.dDdx, r.dDdy};
                applyDifferentials(textureContext(d.scene, sp, rd), sp);
                points.push_back(sp);
                noise.push_back(n);
            }
        }
    }
};

NoiseHits& noiseHits() {
    static NoiseHits h;
    return h;
}

// One material evaluation (what the integrator calls at every hit) at the noise-textured
// first hits; the argument is the texture filter (0 none, 1 analytic).
void BM_MaterialEvaluateAtNoiseHits(benchmark::State& state) {
    NoiseHits& h = noiseHits();
    const RenderContext ctx = h.prepared[state.range(0)]->context();
    for (auto _ : state) {
        for (const SurfacePoint& sp : h.points) {
            const ShadingInputs s = ctx.materials.evaluate(sp);
            benchmark::DoNotOptimize(s);
        }
    }
    state.counters["lookups/s"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * h.points.size(), benchmark::Counter::kIsRate);
    state.counters["points"] = static_cast<double>(h.points.size());
}

// The noise texture alone (NoiseTexture::evaluate: noise value, normalisation, mapping) at
// the same points, without the material around it.
void BM_NoiseTextureAtNoiseHits(benchmark::State& state) {
    NoiseHits& h = noiseHits();
    const Scene& scene = defaultScene().scene;
    const TextureFilter filter = state.range(0) ? TextureFilter::Analytic : TextureFilter::None;
    for (auto _ : state) {
        for (std::size_t i = 0; i < h.points.size(); ++i) {
            const NoiseTexture& t = scene.noises[static_cast<std::size_t>(h.noise[i])];
            const int set = t.definition().texCoord;
            const glm::vec3 v =
                t.evaluate(h.points[i].uv[set], h.points[i].uvJacobian[set], filter, 0.5f);
            benchmark::DoNotOptimize(v);
        }
    }
    state.counters["lookups/s"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * h.points.size(), benchmark::Counter::kIsRate);
}

// The default scene rendered (path tracing, 240 x 135, 4 spp) in each texture filter mode
// (0 none, 1 analytic), on one thread so that the CPU time is the whole render's and stays
// readable when other jobs share the machine.
void BM_RenderDefaultScene(benchmark::State& state) {
    RenderSettings settings;
    settings.width = kWidth / 2;
    settings.height = kHeight / 2;
    settings.spp = 4;
    settings.threads = 1;
    // The render's own camera at this resolution (the prepared one is for kWidth x kHeight).
    const DefaultScene& d = defaultScene();
    MaterialOptions m;
    m.textureFilter = state.range(0) ? TextureFilter::Analytic : TextureFilter::None;
    const PreparedScene prepared(d.scene, Environment::fromFile(scenesDirectory() / "sky.hdr"),
                                 d.camera, settings.width, settings.height, EmbreeOptions{}, m);
    std::uint64_t samples = 0;
    for (auto _ : state) {
        RenderStats stats;
        renderImage(prepared.context(), settings, nullptr, nullptr, &stats);
        samples += stats.samples;
    }
    state.counters["samples/s"] =
        benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}

// A 16 x 16 grid of one 8k-triangle sphere (plus a ground plane), traced with random rays
// into the grid, with the BVH flattened or instanced; the build is timed separately.
struct GridScene {
    Scene scene;
    GridScene() {
        Mesh sphere;
        const int seg = 96, rings = 48;
        for (int r = 0; r <= rings; ++r) {
            const float th = kPi * r / rings;
            for (int s = 0; s <= seg; ++s) {
                const float ph = 2.0f * kPi * s / seg;
                const glm::vec3 n(std::sin(th) * std::cos(ph), std::cos(th),
                                  std::sin(th) * std::sin(ph));
                sphere.positions.push_back(0.4f * n);
                sphere.normals.push_back(n);
            }
        }
        for (int r = 0; r < rings; ++r) {
            for (int s = 0; s < seg; ++s) {
                const std::uint32_t a = r * (seg + 1) + s, b = a + 1, c = a + seg + 1, e = c + 1;
                sphere.indices.insert(sphere.indices.end(), {a, c, b, b, c, e});
            }
        }
        scene.meshes.push_back(sphere);
        for (int i = 0; i < 16; ++i) {
            for (int j = 0; j < 16; ++j) {
                Instance inst;
                inst.mesh = 0;
                inst.objectToWorld =
                    glm::translate(glm::mat4(1.0f), glm::vec3(i - 8.0f, 0.4f, -j - 1.0f));
                scene.instances.push_back(inst);
            }
        }
    }
};

void BM_InstancingTrace(benchmark::State& state) {
    static GridScene grid;
    EmbreeOptions opt;
    opt.instancing = state.range(0) ? Instancing::Always : Instancing::Never;
    const EmbreeScene bvh(grid.scene, opt);
    std::size_t hits = 0, n = 0;
    for (auto _ : state) {
        for (int k = 0; k < 65536; ++k, ++n) {
            PixelSampler rng(k, 0, 0, 9);
            const glm::vec2 u = rng.next2D();
            const glm::vec3 dir = glm::normalize(glm::vec3(u.x * 2 - 1, u.y * 0.6f - 0.5f, -1.0f));
            RayHit hit;
            hits += bvh.intersect({0.0f, 1.0f, 1.0f}, dir, 0.0f, kInf, 0, hit);
        }
    }
    benchmark::DoNotOptimize(hits);
    state.counters["rays/s"] =
        benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}

// The default scene's own meshes (each used once) flattened or each behind an instance:
// what a second BVH level costs when nothing is shared.
void BM_DefaultSceneLevels(benchmark::State& state) {
    DefaultScene& d = defaultScene();
    EmbreeOptions opt;
    opt.instancing = state.range(0) ? Instancing::Always : Instancing::Never;
    const EmbreeScene bvh(d.scene, opt);
    std::size_t hits = 0;
    for (auto _ : state) {
        for (const CameraRay& r : d.rays) {
            RayHit hit;
            hits += bvh.intersect(r.origin, r.direction, r.tMin, kInf, 0, hit);
        }
    }
    benchmark::DoNotOptimize(hits);
    state.counters["rays/s"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * d.rays.size(), benchmark::Counter::kIsRate);
}

void BM_InstancingBuild(benchmark::State& state) {
    static GridScene grid;
    EmbreeOptions opt;
    opt.instancing = state.range(0) ? Instancing::Always : Instancing::Never;
    for (auto _ : state) {
        const EmbreeScene bvh(grid.scene, opt);
        benchmark::DoNotOptimize(bvh.handle());
    }
}

}  // namespace

BENCHMARK(BM_PrimaryRenderer)
    ->ArgName("surface")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_PrimaryRendererSingle)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PrimaryBareIntersect1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PrimaryBareIntersect16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BounceIntersect1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BounceIntersect16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PathTrace)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
// The same with the process's CPU time (all threads) as the clock: rays per CPU-second at
// 2 threads over 1 thread is the parallel efficiency, which other jobs on the machine do
// not distort the way they distort wall-clock scaling (idle spinning counts against it).
BENCHMARK(BM_PathTrace)
    ->Name("BM_PathTraceCpu")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK(BM_MaterialEvaluateAtNoiseHits)
    ->ArgName("filtered")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_NoiseTextureAtNoiseHits)
    ->ArgName("filtered")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RenderDefaultScene)
    ->ArgName("filtered")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_InstancingTrace)
    ->ArgName("instanced")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_DefaultSceneLevels)
    ->ArgName("instanced")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_InstancingBuild)
    ->ArgName("instanced")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
