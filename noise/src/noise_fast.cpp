// Fast paths of GaborNoise: evaluate() and evaluateRow() through Highway's dynamic dispatch
// (the best target of this CPU, AVX-512 where present), the neighbourhood gathering the
// filtered evaluator shares, and the per-thread caches they use (GaborNoise itself stays
// immutable).

// Contracting a*b + c into an FMA would round dx^2 + dy^2 differently from evaluateScalar and
// so, rarely, flip an impulse across the r^2 cut: a jump of 5% of a kernel. Only the implicit
// contraction is turned off; the explicit MulAdd of the math functions stays fused.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=off")
#endif

#include <cmath>
#include <cstddef>
#include <numbers>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise_fast.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "filtered_noise_internal.h"  // usablePoint
#include "noise_simd-inl.h"

HWY_BEFORE_NAMESPACE();
namespace gabor::detail::HWY_NAMESPACE {

float EvaluatePoint(const NoiseConstants& k, glm::vec2 x, NeighbourhoodImpulses& scratch) {
    return EvaluatePointImpl(k, x, scratch);
}

// out[i] = noise at start + float(i) * step, one point at a time (any step).
void EvaluatePoints(const NoiseConstants& k, glm::vec2 start, glm::vec2 step, float* out,
                    std::size_t n, NeighbourhoodImpulses& scratch) {
    for (std::size_t i = 0; i < n; ++i) {
        out[i] = EvaluatePointImpl(k, start + static_cast<float>(i) * step, scratch);
    }
}

void EvaluateRowAlongX(const NoiseConstants& k, glm::vec2 start, float stepX, float* out,
                       std::size_t n, RowScratch& scratch) {
    EvaluateRowImpl(k, start, stepX, out, n, scratch);
}

void GatherImpulses(const NoiseConstants& k, glm::vec2 x, float cullRadius2, int extent,
                    NeighbourhoodImpulses& out) {
    Gather(k, x, cullRadius2, extent, out);
}

const char* ChosenTargetName() {
    return TargetNameImpl();
}

}  // namespace gabor::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace gabor {
namespace detail {

HWY_EXPORT(EvaluatePoint);
HWY_EXPORT(EvaluatePoints);
HWY_EXPORT(EvaluateRowAlongX);
HWY_EXPORT(GatherImpulses);
HWY_EXPORT(ChosenTargetName);

namespace {

bool sameParams(const GaborParams& a, const GaborParams& b) {
    return a.type == b.type && a.K == b.K && a.a == b.a && a.F0 == b.F0 && a.w0 == b.w0 &&
           a.F0Min == b.F0Min && a.F0Max == b.F0Max && a.w0Min == b.w0Min && a.w0Max == b.w0Max &&
           a.impulsesPerKernel == b.impulsesPerKernel && a.seed == b.seed &&
           a.seeding == b.seeding && a.window == b.window;
}

// Each quantity as noise.cpp computes it, so the shared ones are bit-identical.
NoiseConstants makeConstants(const GaborNoise& noise) {
    const GaborParams& p = noise.params();
    NoiseConstants k;
    k.type = p.type;
    k.drawsPerImpulse = p.type == NoiseType::Anisotropic ? 3
                        : p.type == NoiseType::Isotropic ? 4
                                                         : 5;
    k.r = noise.radius();
    k.r2 = k.r * k.r;
    k.piA2 = std::numbers::pi_v<float> * static_cast<float>(p.a * p.a);
    k.smooth = p.window == Window::Smooth;
    k.invR2 = 1.0f / k.r2;
    k.K = static_cast<float>(p.K);
    k.expMinusMean = std::exp(-noise.meanImpulsesPerCell());
    k.cap = noise.maxImpulsesPerCell();
    k.F0 = static_cast<float>(p.F0);
    const auto w0 = static_cast<float>(p.w0);
    k.fx0 = k.F0 * std::cos(w0);
    k.fy0 = k.F0 * std::sin(w0);
    if (p.type == NoiseType::Isotropic) {
        k.angleLo = 0.0f;
        k.angleSpan = 2.0f * std::numbers::pi_v<float>;
    } else if (p.type == NoiseType::BandLimited) {
        k.freqLo = static_cast<float>(p.F0Min);
        k.freqSpan = static_cast<float>(p.F0Max) - k.freqLo;
        k.angleLo = static_cast<float>(p.w0Min);
        k.angleSpan = static_cast<float>(p.w0Max) - k.angleLo;
    }
    k.seed = p.seed;
    k.seeding = p.seeding;
    return k;
}

struct ThreadState {
    bool haveConstants = false;
    GaborParams params;
    NoiseConstants constants;
    NeighbourhoodImpulses points;  // evaluate()'s own; threadNeighbourhood() is separate
    RowScratch row;
};

ThreadState& threadState() {
    thread_local ThreadState state;
    return state;
}

const NoiseConstants& constantsFor(ThreadState& state, const GaborNoise& noise) {
    if (!state.haveConstants || !sameParams(state.params, noise.params())) {
        state.constants = makeConstants(noise);
        state.params = noise.params();
        state.haveConstants = true;
    }
    return state.constants;
}

}  // namespace

const NoiseConstants& noiseConstants(const GaborNoise& noise) {
    return constantsFor(threadState(), noise);
}

void NeighbourhoodImpulses::reserve(std::size_t impulses) {
    const std::size_t need =
        (impulses + 2 * kImpulseBlock + kImpulseBlock - 1) / kImpulseBlock * kImpulseBlock;
    if (need <= capacity_) return;
    arrays_ = hwy::AllocateAligned<float>(5 * need);
    capacity_ = need;
    count = paddedCount = 0;
}

void gatherNeighbourhood(const GaborNoise& noise, glm::vec2 x, float cullRadius2,
                         NeighbourhoodImpulses& out, int extent) {
    HWY_DYNAMIC_DISPATCH(GatherImpulses)(noiseConstants(noise), x, cullRadius2, extent, out);
}

NeighbourhoodImpulses& threadNeighbourhood() {
    thread_local NeighbourhoodImpulses impulses;
    return impulses;
}

const char* simdTargetName() {
    return HWY_DYNAMIC_DISPATCH(ChosenTargetName)();
}

std::vector<std::int64_t> supportedSimdTargets() {
    return hwy::SupportedAndGeneratedTargets();
}

namespace {

float evaluatePoint(const GaborNoise& noise, glm::vec2 x) {
    ThreadState& state = threadState();
    return HWY_DYNAMIC_DISPATCH(EvaluatePoint)(constantsFor(state, noise), x, state.points);
}

void evaluateRow(const GaborNoise& noise, glm::vec2 start, glm::vec2 step, std::span<float> out) {
    ThreadState& state = threadState();
    const NoiseConstants& k = constantsFor(state, noise);
    const std::size_t n = out.size();
    // The shared-cell path needs a step along x shorter than a cell (else nothing is
    // shared), and cell indices small enough to stay exact in float.
    const float limit = 0x1p22f * k.r;
    const float endX = start.x + static_cast<float>(n - 1) * step.x;
    const bool alongX = step.y == 0.0f && step.x != 0.0f && std::abs(step.x) < 0.5f * k.r &&
                        std::abs(start.x) < limit && std::abs(endX) < limit &&
                        std::abs(start.y) < limit && n < (std::size_t{1} << 24);
    if (alongX) {
        HWY_DYNAMIC_DISPATCH(EvaluateRowAlongX)(k, start, step.x, out.data(), n, state.row);
    } else {
        HWY_DYNAMIC_DISPATCH(EvaluatePoints)(k, start, step, out.data(), n, state.points);
    }
}

}  // namespace
}  // namespace detail

// Points beyond 2^24 cells (or not finite) get the mean, 0, as in the filtered evaluator: their
// cell index would overflow the int the SIMD paths convert it to.
float GaborNoise::evaluate(glm::vec2 x) const {
    if (!usablePoint(x, radius())) return 0.0f;
    return detail::evaluatePoint(*this, x);
}

void GaborNoise::evaluateRow(glm::vec2 start, glm::vec2 step, std::span<float> out) const {
    if (out.empty()) return;
    const glm::vec2 last = start + step * static_cast<float>(out.size() - 1);
    if (!usablePoint(start, radius()) || !usablePoint(last, radius())) {
        // A row that leaves the usable square (rare: absurd offsets or scales) point by point.
        for (std::size_t i = 0; i < out.size(); ++i)
            out[i] = evaluate(start + step * static_cast<float>(i));
        return;
    }
    detail::evaluateRow(*this, start, step, out);
}

}  // namespace gabor

#endif  // HWY_ONCE
