#include "aliasing/experiment_masks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <fmt/core.h>

#include "output/image_output.h"

namespace gabortrace {

const char* const kNoiseInteriorMeaning =
    "inside of noise-textured surfaces: every pixel within 2 of it fully hit, read noise, "
    "normals within 25 degrees (no sky, no silhouettes within the pixel filter's reach)";

std::size_t countPixels(std::span<const std::uint8_t> mask) {
    return static_cast<std::size_t>(std::count(mask.begin(), mask.end(), 1));
}

PixelMask hitMask(const CompareImage& gt) {
    PixelMask hits(gt.alpha.size());
    for (std::size_t p = 0; p < hits.size(); ++p)
        hits[p] = gt.alpha[p] > 0.5f ? 1 : 0;
    return hits;
}

PixelMask noiseInteriorMask(const CompareImage& gt, int w, int h) {
    const std::size_t pixels = static_cast<std::size_t>(w) * h;
    if (gt.alpha.size() != pixels || gt.normal.size() != 3 * pixels ||
        (!gt.radii.empty() && gt.radii.size() != pixels)) {
        throw std::invalid_argument(
            fmt::format("noise-interior mask: {}'s alpha, normal or footprint layer is not {}x{}",
                        gt.name, w, h));
    }
    PixelMask mask(pixels, 0);
    const bool haveNoise = !gt.radii.empty();
    auto full = [&](std::size_t p) {
        return gt.alpha[p] > 0.999f && (!haveNoise || gt.radii[p] > 0.0f);
    };
    auto unit = [&](std::size_t p) {
        const float* n = &gt.normal[3 * p];
        const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        return len > 0.0f ? std::array<float, 3>{n[0] / len, n[1] / len, n[2] / len}
                          : std::array<float, 3>{0, 0, 0};
    };
    const int r = kNoiseInteriorReach;
    for (int y = r; y + r < h; ++y) {
        for (int x = r; x + r < w; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + x;
            if (!full(p)) continue;
            const auto np = unit(p);
            bool keep = true;
            for (int dy = -r; dy <= r && keep; ++dy) {
                for (int dx = -r; dx <= r && keep; ++dx) {
                    const std::size_t q = static_cast<std::size_t>(y + dy) * w + (x + dx);
                    const auto nq = unit(q);
                    // cos 25 degrees is 0.906.
                    keep = full(q) && np[0] * nq[0] + np[1] * nq[1] + np[2] * nq[2] > 0.9f;
                }
            }
            mask[p] = keep ? 1 : 0;
        }
    }
    return mask;
}

const CompareImage* footprintSource(std::span<const CompareImage> images) {
    const CompareImage* source = nullptr;
    for (const CompareImage& im : images) {
        if (!im.radii.empty() && (!source || im.spp < source->spp)) source = &im;
    }
    return source;
}

std::vector<NamedMask> footprintMasks(std::span<const float> radii,
                                      std::span<const std::uint8_t> valid) {
    if (radii.size() != valid.size()) {
        throw std::invalid_argument(
            "footprint masks: the footprint layer and the valid mask "
            "differ in size");
    }
    const std::size_t pixels = valid.size();
    std::vector<NamedMask> masks = {
        {"small", fmt::format("noise footprint below {} kernel radii", kFootprintSmallBelow),
         PixelMask(pixels)},
        {"medium",
         fmt::format("noise footprint {} to {} kernel radii", kFootprintSmallBelow,
                     kFootprintLargeFrom),
         PixelMask(pixels)},
        {"large", fmt::format("noise footprint {} kernel radii or more", kFootprintLargeFrom),
         PixelMask(pixels)}};
    for (std::size_t p = 0; p < pixels; ++p) {
        const double r = radii[p];
        if (!valid[p] || !(r > 0.0)) continue;
        masks[r < kFootprintSmallBelow ? 0 : (r < kFootprintLargeFrom ? 1 : 2)].pixels[p] = 1;
    }
    return masks;
}

PixelMask bandMask(std::span<const int> labels, int band) {
    PixelMask mask(labels.size());
    for (std::size_t p = 0; p < labels.size(); ++p)
        mask[p] = labels[p] == band ? 1 : 0;
    return mask;
}

void writeMaskExr(const std::filesystem::path& path, std::span<const std::uint8_t> mask, int w,
                  int h, const std::string& meaning) {
    std::vector<float> values(mask.size());
    for (std::size_t p = 0; p < mask.size(); ++p)
        values[p] = mask[p] ? 1.0f : 0.0f;
    ImageSpecOut spec;
    spec.width = w;
    spec.height = h;
    spec.channels = {"Y"};
    spec.type = PixelType::Float;
    spec.metadata.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
    if (!meaning.empty()) spec.metadata.set("gabortrace:mask", meaning);
    writeImageAtomic(path, spec, values);
}

}  // namespace gabortrace
