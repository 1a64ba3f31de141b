// One image of `gabortrace compare` held in memory for its masks and metrics: linear RGB and,
// picked by channel name from a film or a stored EXR, the layers the masks are made of.
#pragma once

#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace gabortrace {

struct CompareImage {
    std::string name;
    std::string mode;  // ground_truth, unfiltered or filtered
    int spp = 0;
    double seconds = 0.0;
    std::vector<float> rgb;  // 3 per pixel
    // The ground truth keeps what the valid mask is made of (alpha, normal: 3 per pixel), every
    // image the noise footprint; a layer is empty when its source lacks it.
    std::vector<float> alpha, normal, radii;
    // First-hit base colour (3 per pixel), for the texture/lighting split of path-traced images.
    std::vector<float> albedo;
    bool reused = false;  // a stored ground truth, not rendered by this run
};

// The channels `names`, interleaved, of an image whose interleaved channels are called `all`;
// empty when one of them is missing.
std::vector<float> pickChannels(std::span<const float> data, const std::vector<std::string>& all,
                                std::initializer_list<const char*> names);

// Fills the image's layers from interleaved `data` with channel names `names` (R, G, B,
// footprint.radii, albedo.R/G/B, and for the ground truth A and N.X, N.Y, N.Z).
void keepLayers(CompareImage& image, std::span<const float> data,
                const std::vector<std::string>& names);

}  // namespace gabortrace
