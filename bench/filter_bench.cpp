// Cost of filtered against unfiltered Gabor noise, single-threaded, for each mode over a sweep
// of footprint sizes: the pixel filter mapped to noise space is an isotropic Gaussian of
// standard deviation sigma = sigma_p |J| from 0.01 r to 100 r (r = kernel radius), plus a
// 10:1 footprint of the same major axis. Every filtered evaluation includes its per-point
// set-up (FootprintFilter), as a renderer pays it per pixel. Unfiltered evaluate() and the
// scalar filtered walk run in the same binary, the SIMD paths on every Highway target of the CPU
// (name suffix /AVX2 ...), so the ratios come from one run (printed at the end, per target).
// Filtered runs also report, per point, the cells and impulses the SIMD path drew and the
// kernels it kept.
// Figures and the command line: docs/performance.md ("Filtered noise").
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/glm.hpp>

#include "bench_params.h"
#include "gabor/filter.h"
#include "gabor/noise.h"

namespace {

using gabor::bench::benchParams;
using gabor::bench::SimdTarget;

using gabor::GaborNoise;
using gabor::GaborParams;
using gabor::NoiseType;

constexpr int kPoints = 1024;
constexpr double kSigmaP = 0.5;
// sigma / r of the sweep.
constexpr double kSizes[] = {0.01, 0.03, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 2.0, 3.0, 10.0, 100.0};

std::vector<glm::vec2> points() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-5000.0f, 5000.0f);
    std::vector<glm::vec2> p(kPoints);
    for (auto& x : p)
        x = glm::vec2(u(rng), u(rng));
    return p;
}

enum class Method { Unfiltered, Filtered, FilteredScalar, SetUp };

// One iteration evaluates kPoints scattered points.
void run(benchmark::State& state, NoiseType type, Method method, double sizeInRadii, double aspect,
         const SimdTarget& target) {
    if (method == Method::Unfiltered || method == Method::Filtered) gabor::bench::useTarget(target);
    const GaborNoise noise(benchParams(type));
    const std::vector<glm::vec2> xs = points();
    const double s = sizeInRadii * noise.radius() / kSigmaP;
    const double c = std::cos(0.6), sn = std::sin(0.6);
    const glm::mat2 J(glm::dmat2(c, sn, -sn, c) * glm::dmat2(s, 0.0, 0.0, s * aspect));
    gabor::FilterOptions options;
    options.sigmaPixels = kSigmaP;
    double sum = 0.0;
    for (auto _ : state) {
        for (const glm::vec2& x : xs) {
            switch (method) {
                case Method::Unfiltered:
                    sum += noise.evaluate(x);
                    break;
                case Method::Filtered:
                    sum += gabor::evaluateFiltered(noise, x, J, options);
                    break;
                case Method::FilteredScalar:
                    sum += gabor::evaluateFilteredScalar(
                        noise, x, gabor::FootprintFilter(noise, glm::dmat2(J), options));
                    break;
                case Method::SetUp: {
                    // The set-up alone, J scaled by the point so that nothing is hoisted.
                    const gabor::FootprintFilter fp(noise, glm::dmat2(J) * (1.0 + 1e-3 * x.x),
                                                    options);
                    sum += fp.coefficients().amplitude + fp.supportRadius2();
                    break;
                }
            }
        }
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(state.iterations() * kPoints);
    if (method == Method::Filtered) {
        // What the SIMD path did per point, untimed: cells drawn, impulses drawn, kernels kept.
        const gabor::FootprintFilter fp(noise, glm::dmat2(J), options);
        double cells = 0.0, impulses = 0.0, kernels = 0.0, walked = 0.0;
        for (const glm::vec2& x : xs) {
            gabor::FilterStats stats;
            gabor::evaluateFiltered(noise, x, fp, &stats);
            cells += stats.cells;
            impulses += stats.impulses;
            kernels += stats.kernels;
            walked += stats.route == gabor::FilterStats::Route::EllipseWalk;
        }
        state.counters["cells"] = cells / kPoints;
        state.counters["impulses"] = impulses / kPoints;
        state.counters["kernels"] = kernels / kPoints;
        // Share of the points on the SIMD path's ellipse walk (else the disc gather, or none).
        state.counters["walked"] = walked / kPoints;
    }
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    const std::vector<SimdTarget> targets = gabor::bench::simdTargets();
    gabor::bench::RatioReporter ratios;
    for (NoiseType type : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        const std::string mode(gabor::toString(type));
        for (const SimdTarget& target : targets) {
            benchmark::RegisterBenchmark(("unfiltered/" + mode + "/" + target.name).c_str(), run,
                                         type, Method::Unfiltered, 0.0, 1.0, target);
        }
        for (double size : kSizes) {
            char name[96];
            for (double aspect : {1.0, 0.1}) {
                for (const SimdTarget& target : targets) {
                    std::snprintf(name, sizeof name, "filtered/%s/sigma=%gr/aspect=%g/%s",
                                  mode.c_str(), size, 1.0 / aspect, target.name.c_str());
                    benchmark::RegisterBenchmark(name, run, type, Method::Filtered, size, aspect,
                                                 target);
                    char row[96];
                    std::snprintf(row, sizeof row, "%s filtered cost / unfiltered, %g r, %g:1",
                                  mode.c_str(), size, 1.0 / aspect);
                    // A cost ratio: the unfiltered rate over the filtered one.
                    ratios.addRatio(row, target.name, "unfiltered/" + mode + "/" + target.name,
                                    name);
                }
            }
            std::snprintf(name, sizeof name, "filtered_scalar/%s/sigma=%gr", mode.c_str(), size);
            benchmark::RegisterBenchmark(name, run, type, Method::FilteredScalar, size, 1.0,
                                         SimdTarget{});
            std::snprintf(name, sizeof name, "setup/%s/sigma=%gr", mode.c_str(), size);
            benchmark::RegisterBenchmark(name, run, type, Method::SetUp, size, 1.0, SimdTarget{});
        }
    }
    gabor::bench::addMachineContext(targets);
    benchmark::RunSpecifiedBenchmarks(&ratios);
    benchmark::Shutdown();
    return 0;
}
