// The aliasing experiment of `gabortrace plane --compare DIR`: a supersampled ground truth,
// unfiltered 1, 4 and 16 spp and filtered 1 spp of the noise on the plane, their error images,
// masks by distance band, results.json (RMSE per band) and the manifest of the Python report.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <tbb/task_arena.h>
#include <nlohmann/json.hpp>

#include "aliasing/plane_camera.h"
#include "aliasing/plane_render.h"
#include "gabor/noise.h"

namespace gabortrace {

inline constexpr double kPlanePixelFilterSigma = 0.5;  // the Gaussian pixel filter (DESIGN §4)

// One image of the plane, timed.
struct PlaneRendered {
    std::string name;
    PlaneFilter filter = PlaneFilter::Analytic;
    int spp = 1;
    PlaneImage image;
    double seconds = 0.0;
};

// Renders on `arena` with the pixel filter kPlanePixelFilterSigma and the noise's seed.
PlaneRendered renderPlaneTimed(tbb::task_arena& arena, const PlaneCamera& camera,
                               const gabor::GaborNoise& noise, std::string name, PlaneFilter filter,
                               int spp);

const char* planeFilterName(PlaneFilter filter);  // none, analytic

struct PlaneExperimentSettings {
    gabor::GaborParams params;
    std::string noiseParameters;  // the noise as flags, for the files' headers and the manifest
    int groundTruthSpp = 256;
    int threads = 1;  // what `arena` runs on, for the record
    std::string commandLine;
};

// Every file the experiment writes into its folder, for probing before any work.
std::vector<std::string> planeExperimentFiles();

// Renders every variant on `arena`, measures it against the ground truth and writes every file
// of planeExperimentFiles() into `dir` (which must exist), manifest.json and results.json last;
// a failed write removes what was written. Returns results.json's object.
nlohmann::json runPlaneExperiment(const PlaneCamera& camera,
                                  const PlaneExperimentSettings& settings, tbb::task_arena& arena,
                                  const std::filesystem::path& dir);

}  // namespace gabortrace
