// The file's catalogue for `gabortrace info`: animations (with their length), material
// variants and the extensions it lists, read from the parsed model without posing anything.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "gltf_internal.h"

namespace gabortrace::gltf {

void describeFile(const Context& ctx, const tinygltf::Model& model, SceneCatalogue& out) {
    out.extensionsUsed = model.extensionsUsed;
    out.extensionsRequired = model.extensionsRequired;
    out.variants = materialVariants(ctx, model);
    for (std::size_t a = 0; a < model.animations.size(); ++a) {
        const tinygltf::Animation& anim = model.animations[a];
        AnimationInfo info;
        info.name = anim.name.empty() ? fmt::format("animations[{}]", a) : anim.name;
        info.channels = anim.channels.size();
        // The glTF specification requires min and max on animation inputs; a file without
        // them only loses its duration here.
        for (const auto& s : anim.samplers)
            if (s.input >= 0 && static_cast<std::size_t>(s.input) < model.accessors.size()) {
                const auto& max = model.accessors[static_cast<std::size_t>(s.input)].maxValues;
                if (max.size() == 1 && std::isfinite(max[0]) && std::abs(max[0]) < 1e30)
                    info.duration = std::max(info.duration, static_cast<float>(max[0]));
            }
        out.animations.push_back(std::move(info));
    }
}

}  // namespace gabortrace::gltf
