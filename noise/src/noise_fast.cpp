// Fast paths of GaborNoise. Until the SIMD kernels land these forward to the scalar code.
#include "gabor/noise.h"

namespace gabor {

float GaborNoise::evaluate(glm::vec2 x) const { return evaluateScalar(x); }

void GaborNoise::evaluateRow(glm::vec2 start, glm::vec2 step, std::span<float> out) const {
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i] = evaluateScalar(start + static_cast<float>(i) * step);
    }
}

}  // namespace gabor
