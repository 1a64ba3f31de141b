// Internal to the glTF loader (not installed): the GABORTRACE_gabor_noise extension, read from
// the raw JSON in pass 1 (its definitions and every material's references, all validated) and
// bound to the Scene's materials once they exist.
#pragma once

#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "gltf_internal.h"
#include "noise_json.h"

namespace gabortrace::gltf {

struct NoiseBinding {
    std::size_t material = 0;
    noisejson::Slot slot = noisejson::Slot::BaseColor;
    int noise = -1;      // index into NoiseExtension::noises
    float scale = 1.0f;  // the normal slot's normalTexture.scale
};

struct NoiseExtension {
    std::vector<NoiseTexture> noises;
    std::vector<NoiseBinding> bindings;
};

// Throws SceneError naming the file and the field for any bad definition or reference.
NoiseExtension readNoiseExtension(Context& ctx, const nlohmann::json& doc);
// Appends the definitions to scene.noises and points the referencing material slots at them.
void applyNoiseExtension(Context& ctx, NoiseExtension extension, Scene& scene);

}  // namespace gabortrace::gltf
