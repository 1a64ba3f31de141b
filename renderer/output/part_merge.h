// Merging part files (output/part_file.h) into the render they are pieces of: checks that the
// parts belong to one job and cover its pixels and sample range exactly once, then adds their
// exact sums into one film, which resolves to the single render's values bit for bit.
#pragma once

#include <filesystem>
#include <vector>

#include "output/image_output.h"
#include "render/film.h"

namespace gabortrace {

struct MergedRender {
    Film film;
    // The job's header: the first part's attributes without the part's own, with the counts
    // (rays, invalid samples, render time: summed over parts) and samplesCompleted of the whole.
    Metadata metadata;
    bool half = false;
};

// Throws std::runtime_error, one line naming the part file and the field at fault: parts of
// different jobs, tiles or sample ranges that overlap or leave a gap, unreadable, truncated or
// non-gabortrace files.
MergedRender mergeParts(const std::vector<std::filesystem::path>& parts);

}  // namespace gabortrace
