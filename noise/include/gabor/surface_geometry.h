// The geometry that surface and sliced solid noise are evaluated from: a shading point with its
// normal (and, for oriented noise, the tangent direction field there), a tangent frame, and the
// tangent-plane Jacobian M that expresses the pixel footprint in that frame for filtering.
#pragma once

#include <string>

#include <glm/mat2x2.hpp>
#include <glm/vec3.hpp>

namespace gabor {

struct SurfacePoint {
    // Position in noise units: world or object space, scaled by the caller (the same units as
    // the screen derivatives dp/dx, dp/dy passed for filtering).
    glm::vec3 p{0.0f};
    // Surface normal, any non-zero length. Only its direction is used.
    glm::vec3 n{0.0f, 0.0f, 1.0f};
    // The tangent direction field at p (a constant world direction, a mesh TANGENT, ...), any
    // non-zero length; it is projected onto the tangent plane. Read only by noise whose kernels
    // are oriented relative to it (SurfaceNoise::usesDirection()); ignored otherwise.
    glm::vec3 direction{0.0f};
};

// An orthonormal basis (t, b) of the tangent plane. The noise values do not depend on which one
// a caller uses (up to float rounding): the frame only carries the Jacobian M.
struct TangentFrame {
    glm::vec3 t{1.0f, 0.0f, 0.0f};
    glm::vec3 b{0.0f, 1.0f, 0.0f};
};

// A right-handed frame (t, b, n) for a unit normal, with no branch and no singularity (Duff et al.
// 2017, "Building an orthonormal basis, revisited"). It jumps where n.z changes sign; the
// evaluators are frame-free, so that jump shows nowhere.
TangentFrame tangentFrame(glm::vec3 unitNormal);

// M = [dpdx.t  dpdy.t ; dpdx.b  dpdy.b]: the footprint's screen derivatives expressed in the
// frame, column 0 for +1 pixel in x, column 1 for +1 pixel in y (glm::mat2 is column-major).
// The derivatives need not lie in the tangent plane; only their tangential part counts.
glm::mat2 tangentJacobian(const TangentFrame& frame, glm::vec3 dpdx, glm::vec3 dpdy);

// Empty when s can be evaluated, else one line naming the field at fault: a normal that is zero
// or not finite, a position that is not finite, or (when needsDirection) a direction that is
// zero, not finite or parallel to the normal. The evaluators answer such points with the noise's
// mean 0 instead of failing; this is for callers that want to report them.
std::string validateSurfacePoint(const SurfacePoint& s, bool needsDirection);

}  // namespace gabor
