// `gabortrace compare --farm`: its ground truth rendered on a Dask cluster by the farm driver
// (experiments/gabortrace_experiments/farm.py) as part files, merged here into the film the
// compare would have rendered itself, bit for bit.
#pragma once

#include <string>
#include <vector>

#include "output/part_merge.h"

namespace gabortrace::cli {

// `where`: a scheduler address (tcp://HOST:PORT) or local:K (a LocalCluster of K processes).
// Throws "--farm <where>: ..." (one line) when it is neither.
void checkFarmFlag(const std::string& where);

// Runs the driver with the Python of the report (reportPython()) on `renderArgs` (the options
// of `gabortrace render` after the scene) split into `tiles` x `chunks` parts, and merges
// the parts. Fails with one line, the driver's own error, when the farm does.
MergedRender renderOnFarm(const std::string& where, const std::string& scene,
                          const std::vector<std::string>& renderArgs, int tiles, int chunks,
                          bool quiet);

}  // namespace gabortrace::cli
