// Cost of the noise's value and gradient in one pass (gabor/gradient.h) against the value alone,
// single-threaded, on the CPU's best Highway target, for each mode: 2D unfiltered and filtered
// (an isotropic footprint of sigma = 0.1 r and a 4:1 one of major axis 0.3 r, set-up included),
// surface and sliced noise unfiltered and filtered (footprint 0.3 r by 0.1 r in the plane).
// The target (docs/performance.md, "Relief"): value + gradient <= 1.5 x the value. The 2D
// cases run with both kernel windows (names ending /smooth: Window::Smooth), for the smooth
// window's cost.
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/glm.hpp>

#include "bench_params.h"
#include "gabor/filter.h"
#include "gabor/gradient.h"
#include "gabor/noise.h"
#include "gabor/solid_noise.h"
#include "gabor/surface_noise.h"

namespace {

using gabor::NoiseType;

constexpr int kPoints = 1024;

std::vector<glm::vec2> points2D() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-5000.0f, 5000.0f);
    std::vector<glm::vec2> p(kPoints);
    for (auto& x : p)
        x = glm::vec2(u(rng), u(rng));
    return p;
}

std::vector<gabor::SurfacePoint> points3D() {
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> u(-3000.0f, 3000.0f), d(-1.0f, 1.0f);
    std::vector<gabor::SurfacePoint> p(kPoints);
    for (auto& s : p) {
        s.p = glm::vec3(u(rng), u(rng), u(rng));
        s.n = glm::vec3(d(rng), d(rng), d(rng));
        s.direction = glm::vec3(0.7f, -0.2f, 0.4f);
    }
    return p;
}

// 0: unfiltered, 1: isotropic 0.1 r, 2: 4:1 of major axis 0.3 r (sigma_p = 0.5).
glm::mat2 footprint2D(int kind, double r) {
    if (kind == 0) return glm::mat2(0.0f);
    const double s = (kind == 1 ? 0.1 : 0.3) * r / 0.5;
    const double c = std::cos(0.6), sn = std::sin(0.6);
    return glm::mat2(glm::dmat2(c, sn, -sn, c) * glm::dmat2(s, 0.0, 0.0, kind == 1 ? s : 0.25 * s));
}

void Bench2D(benchmark::State& state, NoiseType type, int kind, bool gradient, bool smooth) {
    gabor::GaborParams params = gabor::bench::benchParams(type);
    if (smooth) params.window = gabor::Window::Smooth;
    const gabor::GaborNoise noise(params);
    const std::vector<glm::vec2> xs = points2D();
    const glm::mat2 J = footprint2D(kind, noise.radius());
    double sum = 0.0;
    for (auto _ : state) {
        for (const glm::vec2& x : xs) {
            if (kind == 0) {
                sum +=
                    gradient ? gabor::evaluateWithGradient(noise, x).gradient.x : noise.evaluate(x);
            } else {
                sum += gradient ? gabor::evaluateFilteredWithGradient(noise, x, J).gradient.x
                                : gabor::evaluateFiltered(noise, x, J);
            }
        }
    }
    benchmark::DoNotOptimize(sum);
    state.SetItemsProcessed(state.iterations() * kPoints);
}

void BenchSurface(benchmark::State& state, NoiseType type, bool filtered, bool gradient) {
    const gabor::SurfaceNoise noise(gabor::bench::benchParams(type));
    const std::vector<gabor::SurfacePoint> ps = points3D();
    const float r = noise.radius();
    double sum = 0.0;
    for (auto _ : state) {
        for (const gabor::SurfacePoint& s : ps) {
            const glm::vec3 n = glm::normalize(s.n);
            const glm::vec3 t = glm::normalize(glm::cross(n, glm::vec3(0.3f, 0.5f, 0.8f)));
            const glm::vec3 dx = filtered ? 0.6f * r * t : glm::vec3(0.0f);
            const glm::vec3 dy = filtered ? 0.2f * r * glm::cross(n, t) : glm::vec3(0.0f);
            if (!filtered) {
                sum +=
                    gradient ? gabor::evaluateWithGradient(noise, s).gradient.x : noise.evaluate(s);
            } else {
                sum += gradient ? gabor::evaluateFilteredWithGradient(noise, s, dx, dy).gradient.x
                                : noise.evaluateFiltered(s, dx, dy);
            }
        }
    }
    benchmark::DoNotOptimize(sum);
    state.SetItemsProcessed(state.iterations() * kPoints);
}

void BenchSliced(benchmark::State& state, NoiseType type, bool filtered, bool gradient) {
    gabor::SolidParams sp;
    sp.noise = gabor::bench::benchParams(type);
    if (type == NoiseType::BandLimited) sp.noise.w0Max = 2.0 * 3.141592653589793;
    sp.direction = glm::dvec3(0.48, -0.6, 0.64);
    const gabor::SolidNoise noise(sp);
    const std::vector<gabor::SurfacePoint> ps = points3D();
    const float r = noise.radius();
    double sum = 0.0;
    for (auto _ : state) {
        for (const gabor::SurfacePoint& s : ps) {
            const glm::vec3 n = glm::normalize(s.n);
            const glm::vec3 t = glm::normalize(glm::cross(n, glm::vec3(0.3f, 0.5f, 0.8f)));
            const glm::vec3 dx = filtered ? 0.6f * r * t : glm::vec3(0.0f);
            const glm::vec3 dy = filtered ? 0.2f * r * glm::cross(n, t) : glm::vec3(0.0f);
            sum += gradient ? gabor::evaluateSlicedWithGradient(noise, s, dx, dy).gradient.x
                            : noise.evaluateSliced(s, dx, dy);
        }
    }
    benchmark::DoNotOptimize(sum);
    state.SetItemsProcessed(state.iterations() * kPoints);
}

const char* typeName(NoiseType t) {
    return t == NoiseType::Anisotropic ? "anisotropic"
           : t == NoiseType::Isotropic ? "isotropic"
                                       : "bandlimited";
}

int registerAll() {
    const char* kinds2D[] = {"unfiltered", "filtered_iso_0.1r", "filtered_4to1_0.3r"};
    for (NoiseType t : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        for (int kind = 0; kind < 3; ++kind)
            for (bool smooth : {false, true})
                for (bool g : {false, true})
                    benchmark::RegisterBenchmark(
                        (std::string("2d/") + typeName(t) + "/" + kinds2D[kind] +
                         (g ? "/value+gradient" : "/value") + (smooth ? "/smooth" : ""))
                            .c_str(),
                        Bench2D, t, kind, g, smooth);
        for (bool f : {false, true})
            for (bool g : {false, true}) {
                benchmark::RegisterBenchmark(
                    (std::string("surface/") + typeName(t) + (f ? "/filtered" : "/unfiltered") +
                     (g ? "/value+gradient" : "/value"))
                        .c_str(),
                    BenchSurface, t, f, g);
                benchmark::RegisterBenchmark(
                    (std::string("sliced/") + typeName(t) + (f ? "/filtered" : "/unfiltered") +
                     (g ? "/value+gradient" : "/value"))
                        .c_str(),
                    BenchSliced, t, f, g);
            }
    }
    return 0;
}

const int kRegistered = registerAll();

}  // namespace

BENCHMARK_MAIN();
