// Evaluations per second, single-threaded, of surface noise, sliced solid noise and solid noise
// beside 2D noise in the same binary, so that their ratios come from one run. Unfiltered and
// filtered (a footprint of 0.25 r x 0.1 r in the tangent plane, a typical mid-distance pixel),
// at 16 and 64 impulses per kernel, isotropic and anisotropic, each SIMD path on every Highway
// target of the CPU (name suffix /AVX2 ...) beside its scalar reference; the ratios are printed
// at the end, per target. Surface points cycle over 4096 points of a sphere of radius 8 r (so the
// normals cover every direction); 2D points over a 64 x 64 grid of spacing 1. Figures and the
// command line: docs/performance.md.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/glm.hpp>

#include "bench_params.h"
#include "gabor/filter.h"
#include "gabor/noise.h"
#include "gabor/solid_noise.h"
#include "gabor/surface_noise.h"

namespace {

using namespace gabor;
using bench::SimdTarget;

constexpr int kPoints = 4096;

GaborParams benchParams(NoiseType type, int impulses) {
    GaborParams p;  // a = 0.05 (r = 19.5), F0 = 0.0625
    p.type = type;
    p.impulsesPerKernel = impulses;
    return p;
}

struct SurfaceQuery {
    SurfacePoint s;
    glm::vec3 dpdx, dpdy;
};

// Points of a sphere by the golden-angle spiral, each with a footprint in its tangent plane.
std::vector<SurfaceQuery> sphereQueries(float r) {
    std::vector<SurfaceQuery> out;
    const float R = 8.0f * r;
    for (int i = 0; i < kPoints; ++i) {
        const float z = 1.0f - 2.0f * (static_cast<float>(i) + 0.5f) / kPoints;
        const float phi = 2.39996323f * static_cast<float>(i);
        const float rho = std::sqrt(1.0f - z * z);
        const glm::vec3 n(rho * std::cos(phi), rho * std::sin(phi), z);
        const TangentFrame f = tangentFrame(n);
        SurfaceQuery q;
        q.s = {glm::vec3(17.0f, -5.0f, 3.0f) + R * n, n, glm::vec3(1.0f, 0.3f, 0.1f)};
        q.dpdx = 0.25f * r * (0.8f * f.t + 0.6f * f.b);
        q.dpdy = 0.1f * r * (-0.6f * f.t + 0.8f * f.b);
        out.push_back(q);
    }
    return out;
}

enum class Kind {
    Plane2D,
    Plane2DScalar,
    Plane2DFiltered,
    Plane2DFilteredScalar,
    Surface,
    SurfaceScalar,
    SurfaceFiltered,
    SurfaceFilteredScalar,
    Solid,
    SolidScalar,
    SlicedFiltered,
    SlicedFilteredScalar,
};

// Each SIMD kind and its scalar reference.
constexpr std::pair<Kind, Kind> kReferences[] = {
    {Kind::Plane2D, Kind::Plane2DScalar},
    {Kind::Plane2DFiltered, Kind::Plane2DFilteredScalar},
    {Kind::Surface, Kind::SurfaceScalar},
    {Kind::SurfaceFiltered, Kind::SurfaceFilteredScalar},
    {Kind::Solid, Kind::SolidScalar},
    {Kind::SlicedFiltered, Kind::SlicedFilteredScalar},
};

// The scalar reference of a SIMD kind (a scalar kind is its own).
Kind referenceOf(Kind k) {
    for (const auto& [simd, scalar] : kReferences) {
        if (simd == k) return scalar;
    }
    return k;
}

bool isScalar(Kind k) { return referenceOf(k) == k; }

const char* kindName(Kind k) {
    switch (k) {
        case Kind::Plane2D: return "2d/evaluate";
        case Kind::Plane2DScalar: return "2d/scalar";
        case Kind::Plane2DFiltered: return "2d/filtered";
        case Kind::Plane2DFilteredScalar:
            return "2d/filtered_scalar";
        case Kind::Surface: return "surface/evaluate";
        case Kind::SurfaceScalar: return "surface/scalar";
        case Kind::SurfaceFiltered: return "surface/filtered";
        case Kind::SurfaceFilteredScalar:
            return "surface/filtered_scalar";
        case Kind::Solid: return "solid/evaluate";
        case Kind::SolidScalar: return "solid/scalar";
        case Kind::SlicedFiltered: return "sliced/filtered";
        case Kind::SlicedFilteredScalar:
            return "sliced/filtered_scalar";
    }
    return "";
}

// One iteration evaluates 64 points.
void run(benchmark::State& state, Kind kind, NoiseType type, int impulses,
         const SimdTarget& target) {
    if (!isScalar(kind)) bench::useTarget(target);
    const GaborParams p = benchParams(type, impulses);
    const GaborNoise plane(p);
    const SurfaceNoise surface(p);
    SolidParams sp;
    sp.noise = p;
    sp.direction = glm::dvec3(0.48, -0.6, 0.64);
    const SolidNoise solid(sp);
    const std::vector<SurfaceQuery> qs = sphereQueries(surface.radius());
    // The 2D footprint: orthogonal columns of 0.25 r and 0.1 r, as the surface one.
    const glm::mat2 J2D = surface.radius() * glm::mat2(0.2f, 0.15f, -0.06f, 0.08f);
    std::size_t i = 0;
    for (auto _ : state) {
        float acc = 0.0f;
        for (int k = 0; k < 64; ++k, i = (i + 1) % kPoints) {
            const SurfaceQuery& q = qs[i];
            const glm::vec2 x(static_cast<float>(i % 64) + 0.5f, static_cast<float>(i / 64) + 0.5f);
            switch (kind) {
                case Kind::Plane2D: acc += plane.evaluate(x); break;
                case Kind::Plane2DScalar: acc += plane.evaluateScalar(x); break;
                case Kind::Plane2DFiltered: acc += evaluateFiltered(plane, x, J2D); break;
                case Kind::Plane2DFilteredScalar:
                    // The set-up as evaluateFiltered pays it, then the scalar walk.
                    acc += evaluateFilteredScalar(
                        plane, x, FootprintFilter(plane, glm::dmat2(J2D), FilterOptions{}));
                    break;
                case Kind::Surface: acc += surface.evaluate(q.s); break;
                case Kind::SurfaceScalar: acc += surface.evaluateScalar(q.s); break;
                case Kind::SurfaceFiltered:
                    acc += surface.evaluateFiltered(q.s, q.dpdx, q.dpdy);
                    break;
                case Kind::SurfaceFilteredScalar:
                    acc += surface.evaluateFilteredScalar(q.s, q.dpdx, q.dpdy);
                    break;
                case Kind::Solid: acc += solid.evaluate(q.s.p); break;
                case Kind::SolidScalar: acc += solid.evaluateScalar(q.s.p); break;
                case Kind::SlicedFiltered: acc += solid.evaluateSliced(q.s, q.dpdx, q.dpdy); break;
                case Kind::SlicedFilteredScalar:
                    acc += solid.evaluateSlicedScalar(q.s, q.dpdx, q.dpdy);
                    break;
            }
        }
        benchmark::DoNotOptimize(acc);
    }
    state.SetItemsProcessed(state.iterations() * 64);
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    const std::vector<SimdTarget> targets = bench::simdTargets();
    bench::RatioReporter ratios;
    for (NoiseType type : {NoiseType::Isotropic, NoiseType::Anisotropic}) {
        for (int impulses : {16, 64}) {
            auto nameOf = [&](Kind kind, const std::string& target) {
                return std::string(toString(type)) + "/" + kindName(kind) + "/" +
                       std::to_string(impulses) + (target.empty() ? "" : "/" + target);
            };
            for (Kind kind : {Kind::Plane2D, Kind::Plane2DFiltered, Kind::Surface,
                              Kind::SurfaceFiltered, Kind::Solid, Kind::SlicedFiltered}) {
                const Kind reference = referenceOf(kind);
                benchmark::RegisterBenchmark(nameOf(reference, "").c_str(), run, reference, type,
                                             impulses, SimdTarget{})
                    ->Unit(benchmark::kMicrosecond);
                for (const SimdTarget& target : targets) {
                    benchmark::RegisterBenchmark(nameOf(kind, target.name).c_str(), run, kind, type,
                                                 impulses, target)
                        ->Unit(benchmark::kMicrosecond);
                    ratios.addRatio(std::string(toString(type)) + " " + kindName(kind) +
                                        " / scalar, " + std::to_string(impulses) + " impulses",
                                    target.name, nameOf(kind, target.name), nameOf(reference, ""));
                }
            }
        }
    }
    bench::addMachineContext(targets);
    benchmark::RunSpecifiedBenchmarks(&ratios);
    benchmark::Shutdown();
    return 0;
}
