// Writing a finished (or interrupted) render: a multi-layer EXR (beauty RGBA, albedo, normal,
// depth, sample count, uv, noise footprint; float or half; header metadata) and a PNG preview
// of the beauty through an OpenColorIO display transform, beside it with the same stem.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "output/image_output.h"
#include "render/film.h"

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

// The same display transform applied in place to interleaved linear RGB (w x h x 3), for
// previews that never become a file (the explorer's look-dev). Returns the description.
std::string applyDisplayTransform(std::vector<float>& rgb, int w, int h,
                                  const std::filesystem::path& ocioConfig = {});

// The EXR's spec and interleaved pixels (the layers above, half values saturated), for writers
// that add layers of their own (part files).
ImageSpecOut renderExrSpec(const Film& film, bool half, const Metadata& metadata);
std::vector<float> renderExrPixels(const Film& film, const ImageSpecOut& spec);

// The same, staged (image_output.h): written in full and flushed, not yet in place.
StagedFile stageRenderExr(const std::filesystem::path& path, const Film& film, bool half,
                          const Metadata& metadata);
// `metadata` goes into the PNG's text chunks; `description` receives writePreviewPng's result.
StagedFile stagePreviewPng(const std::filesystem::path& path, const Film& film,
                           const Metadata& metadata = {}, std::string* description = nullptr);

// The EXR and its PNG preview as a pair: both staged before either is renamed into place, the
// EXR first, and both carrying one fresh gabortrace:renderId, so that a kill between the two
// renames leaves a pair whose ids differ instead of one nobody can tell apart, and a failed
// write of either leaves both previous files as they were. Returns the id.
std::string writeRenderPair(const std::filesystem::path& exr, const std::filesystem::path& png,
                            const Film& film, bool half, Metadata metadata);

// A new id for a render: 128 random bits in hex.
std::string newRenderId();

// out.exr -> out.png
std::filesystem::path previewPathFor(const std::filesystem::path& exr);

// The configuration file writePreviewPng would use with an empty argument.
std::filesystem::path defaultOcioConfigPath();

}  // namespace gabortrace
