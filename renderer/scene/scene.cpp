// Small helpers of the Scene representation.
#include "scene/scene.h"

#include <glm/common.hpp>

namespace gabortrace {

void Bounds::extend(glm::vec3 p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
}

void Bounds::extend(const Bounds& b) {
    if (b.empty()) return;
    extend(b.lo);
    extend(b.hi);
}

}  // namespace gabortrace
