// Evaluations per second of the 2D Gabor noise, single-threaded, for each mode at 1, 4, 16
// and 64 impulses per kernel: the plain scalar reference (evaluateScalar), the SIMD per-point
// path (evaluate) and the SIMD row path (evaluateRow over 512-pixel rows), the SIMD paths on
// every Highway target of the CPU (name suffix /AVX2 ...), all in one binary so that their
// ratios come from one run (printed at the end). The points are a 512 x 512 image at scale 1 (pixel
// centres at (i + 0.5, j + 0.5)) with the default a = 0.05, cycled row by row. At 64 impulses the
// SIMD paths run with the smooth window too (names .../64/smooth/TARGET), against the truncated.
// Figures and the command line: docs/performance.md.
#include <cstdio>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/vec2.hpp>

#include "bench_params.h"
#include "gabor/noise.h"

namespace {

using gabor::bench::benchParams;
using gabor::bench::SimdTarget;

using gabor::GaborNoise;
using gabor::GaborParams;
using gabor::NoiseType;

constexpr int kImageSize = 512;

enum class Method { Scalar, Evaluate, Row };

// One iteration evaluates one image row of kImageSize pixels; rows cycle through the image.
void runRow(benchmark::State& state, NoiseType type, int impulses, Method method,
            const SimdTarget& target, gabor::Window window) {
    if (method != Method::Scalar) gabor::bench::useTarget(target);
    GaborParams params = benchParams(type, impulses);
    params.window = window;
    const GaborNoise noise(params);
    std::vector<float> row(kImageSize);
    int y = 0;
    for (auto _ : state) {
        const glm::vec2 start(0.5f, static_cast<float>(y) + 0.5f);
        const glm::vec2 step(1.0f, 0.0f);
        switch (method) {
            case Method::Scalar:
                for (int i = 0; i < kImageSize; ++i) {
                    row[i] = noise.evaluateScalar(start + static_cast<float>(i) * step);
                }
                break;
            case Method::Evaluate:
                for (int i = 0; i < kImageSize; ++i) {
                    row[i] = noise.evaluate(start + static_cast<float>(i) * step);
                }
                break;
            case Method::Row:
                noise.evaluateRow(start, step, row);
                break;
        }
        benchmark::DoNotOptimize(row.data());
        benchmark::ClobberMemory();
        y = (y + 1) % kImageSize;
    }
    state.SetItemsProcessed(state.iterations() * kImageSize);
}

const char* methodName(Method m) {
    switch (m) {
        case Method::Scalar:
            return "scalar";
        case Method::Evaluate:
            return "evaluate";
        case Method::Row:
            return "row";
    }
    return "";
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    const std::vector<SimdTarget> targets = gabor::bench::simdTargets();
    gabor::bench::RatioReporter ratios;
    for (NoiseType type : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        for (int impulses : {1, 4, 16, 64}) {
            const std::string mode(gabor::toString(type));
            const std::string count = std::to_string(impulses);
            const std::string scalar = mode + "/scalar/" + count;
            benchmark::RegisterBenchmark(scalar.c_str(), runRow, type, impulses, Method::Scalar,
                                         SimdTarget{}, gabor::Window::Truncated)
                ->Unit(benchmark::kMicrosecond);
            for (const SimdTarget& target : targets) {
                for (Method method : {Method::Evaluate, Method::Row}) {
                    const std::string name =
                        mode + "/" + methodName(method) + "/" + count + "/" + target.name;
                    benchmark::RegisterBenchmark(name.c_str(), runRow, type, impulses, method,
                                                 target, gabor::Window::Truncated)
                        ->Unit(benchmark::kMicrosecond);
                    ratios.addRatio(
                        mode + " " + methodName(method) + " / scalar, " + count + " impulses",
                        target.name, name, scalar);
                    if (impulses != 64) continue;
                    const std::string smooth =
                        mode + "/" + methodName(method) + "/" + count + "/smooth/" + target.name;
                    benchmark::RegisterBenchmark(smooth.c_str(), runRow, type, impulses, method,
                                                 target, gabor::Window::Smooth)
                        ->Unit(benchmark::kMicrosecond);
                    ratios.addRatio(mode + " " + methodName(method) + " smooth / truncated, " +
                                        count + " impulses",
                                    target.name, smooth, name);
                }
            }
        }
    }
    gabor::bench::addMachineContext(targets);
    benchmark::RunSpecifiedBenchmarks(&ratios);
    benchmark::Shutdown();
    return 0;
}
