#include "aliasing/compare_image.h"

#include <algorithm>
#include <cstddef>

namespace gabortrace {

std::vector<float> pickChannels(std::span<const float> data, const std::vector<std::string>& all,
                                std::initializer_list<const char*> names) {
    std::vector<int> index;
    for (const char* n : names) {
        const auto it = std::find(all.begin(), all.end(), n);
        if (it == all.end()) return {};
        index.push_back(static_cast<int>(it - all.begin()));
    }
    const std::size_t stride = all.size(), pixels = data.size() / stride;
    std::vector<float> out(pixels * index.size());
    for (std::size_t p = 0; p < pixels; ++p) {
        for (std::size_t c = 0; c < index.size(); ++c) {
            out[p * index.size() + c] = data[p * stride + index[c]];
        }
    }
    return out;
}

void keepLayers(CompareImage& image, std::span<const float> data,
                const std::vector<std::string>& names) {
    image.rgb = pickChannels(data, names, {"R", "G", "B"});
    image.radii = pickChannels(data, names, {"footprint.radii"});
    image.albedo = pickChannels(data, names, {"albedo.R", "albedo.G", "albedo.B"});
    if (image.mode == "ground_truth") {
        image.alpha = pickChannels(data, names, {"A"});
        image.normal = pickChannels(data, names, {"N.X", "N.Y", "N.Z"});
    }
}

}  // namespace gabortrace
