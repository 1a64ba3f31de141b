// Writing a finished (or interrupted) render: a multi-layer EXR (beauty RGBA, albedo, normal,
// depth, sample count, uv, noise footprint; float or half; header metadata) and a PNG preview
// of the beauty through an OpenColorIO display transform, beside it with the same stem.
#pragma once

#include <filesystem>
#include <string>

#include "render/film.h"
#include "output/image_output.h"

namespace gabortrace {

// The EXR: layers as Film::channelNames(), the crop as the data window of the full
// display window. With `half`, every layer but sampleCount is half float (half counts only to
// 2048 exactly).
void writeRenderExr(const std::filesystem::path& path, const Film& film, bool half,
                    const Metadata& metadata);

// The PNG preview, with the view transform of `ocioConfig` (an OCIO config file; empty =
// $OCIO when set, else the shipped scenes/ocio/config.ocio): scene_linear -> default
// display and view. Returns a one-line description of the transform used.
std::string writePreviewPng(const std::filesystem::path& path, const Film& film,
                            const std::filesystem::path& ocioConfig = {});

// out.exr -> out.png
std::filesystem::path previewPathFor(const std::filesystem::path& exr);

// The configuration file writePreviewPng would use with an empty argument.
std::filesystem::path defaultOcioConfigPath();

}  // namespace gabortrace
