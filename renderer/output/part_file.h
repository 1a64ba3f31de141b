// Part files: the EXR of one piece of a render split over machines (a tile, a sample range, or
// both). Beside the usual layers it carries the film's exact sums and counts (the exact.*
// channels of Film::exactChannelNames()) and the job it belongs to, so `gabortrace merge` can
// rebuild the single render's film bit for bit.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "output/image_output.h"
#include "render/film.h"

namespace gabortrace {

// The header attributes every part of one job has in common (the content hashes and every
// option that changes pixels); merge refuses parts that differ in any of them.
const std::vector<std::string>& partJobFields();

// A part's own attributes (not the job's), which merge leaves out of its output.
inline constexpr std::string_view kPartAttribute = "gabortrace:part";        // 1
inline constexpr std::string_view kTileAttribute = "gabortrace:tile";        // "X0 Y0 X1 Y1"
inline constexpr std::string_view kSamplesAttribute = "gabortrace:samples";  // "FIRST COUNT"
inline constexpr std::string_view kExactLayersAttribute = "gabortrace:exactLayers";

// The part EXR, staged: the render's layers (float or half) and the exact.* layers (always
// float); `metadata` must already hold the job and part attributes.
StagedFile stagePartExr(const std::filesystem::path& path, const Film& film, bool half,
                        const Metadata& metadata);

// A part's header, read and checked (a readable EXR, gabortrace:part 1, the tile and sample
// range attributes, the exact layers). Throws std::runtime_error "<file>: <field>: <why>".
struct PartHeader {
    std::filesystem::path path;
    Metadata metadata;  // the gabortrace:* attributes and Software
    PixelRect tile;     // absolute pixels, the EXR's data window
    int fullWidth = 0, fullHeight = 0;
    int firstSample = 0, sampleCount = 0;
    bool half = false;
};
PartHeader readPartHeader(const std::filesystem::path& path);

// The exact.* values of the part's pixels (Film::exactChannelNames() interleaved over the
// tile). Throws "<file>: pixels: ..." for a truncated or damaged file.
std::vector<float> readPartState(const PartHeader& part);

// Throws std::runtime_error "<file>: <field>: <why>", the one-line refusal of a part file that
// part_file.cpp and part_merge.cpp share.
[[noreturn]] void refusePart(const std::filesystem::path& path, std::string_view field,
                             const std::string& why);

// The attribute `name`, or null.
const Metadata::Entry* findEntry(const Metadata& metadata, std::string_view name);
// Its value as text (numbers as the header holds them), "" when absent.
std::string entryText(const Metadata& metadata, std::string_view name);

}  // namespace gabortrace
