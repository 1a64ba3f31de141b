// The noise parameters the noise-library benchmarks share, so that their figures in
// docs/performance.md describe the same noise: the library defaults (K = 1, a = 0.05, so
// r = 19.5; F0 = 0.0625, w0 = pi / 4), band-limited over F0 in [0.03, 0.09] and w0 in [0, pi].
#pragma once

#include "gabor/params.h"

namespace gabor::bench {

inline GaborParams benchParams(NoiseType type, int impulses = 64) {
    GaborParams p;
    p.type = type;
    p.impulsesPerKernel = impulses;
    if (type == NoiseType::BandLimited) {
        p.F0Min = 0.03;
        p.F0Max = 0.09;
        p.w0Min = 0.0;
        p.w0Max = 3.141592653589793;
    }
    return p;
}

}  // namespace gabor::bench
