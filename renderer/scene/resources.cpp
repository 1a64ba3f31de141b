#include "scene/resources.h"

#include <cstdlib>

namespace gabortrace {

std::filesystem::path scenesDirectory() {
    if (const char* env = std::getenv("GABORTRACE_SCENES"); env && *env) return env;
    return std::filesystem::path(GABORTRACE_SOURCE_DIR) / "scenes";
}

}  // namespace gabortrace
