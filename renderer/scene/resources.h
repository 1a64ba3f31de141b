// Where the files gabortrace ships live: the scenes folder (default scene, sky, colour
// configuration), found through $GABORTRACE_SCENES or else the source tree the binary was
// built from.
#pragma once

#include <filesystem>

namespace gabortrace {

// $GABORTRACE_SCENES when set and non-empty, else <source dir>/scenes.
std::filesystem::path scenesDirectory();

}  // namespace gabortrace
