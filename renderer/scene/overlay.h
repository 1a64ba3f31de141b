// Noise overlays (`gabortrace render --overlay FILE.json`): Gabor noise put on named or
// indexed materials of a loaded glTF scene without editing the file, so that any asset (the
// Khronos samples) can be rendered with noise. The format is in docs/gltf-extension.md.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <glm/vec4.hpp>

#include "scene/scene.h"
#include "texture/noise_texture.h"

namespace gabortrace {

class NoiseOverlay {
public:
    // Reads and validates the file: the definitions, every field's type and range, every
    // noise index. Material names are resolved by apply(). Throws SceneError
    // "<file>: <field>: <problem>" (gltf_loader.h).
    static NoiseOverlay load(const std::filesystem::path& file);
    // The same for an overlay held in memory (the explorer's look-dev), `name` standing for
    // the file in messages.
    static NoiseOverlay parse(const std::string& text, const std::filesystem::path& name);

    // Appends the definitions to scene.noises and binds them to the selected materials (a
    // noise replaces whatever texture or noise the slot had). Throws SceneError naming the
    // overlay file and the field when a material name or index is not in the scene; the scene
    // is left unchanged then.
    void apply(Scene& scene) const;

    const std::filesystem::path& file() const { return file_; }
    std::size_t noiseCount() const { return noises_.size(); }

    // One entry of "materials": which material(s), and what to put there.
    struct Assignment {
        std::variant<std::size_t, std::string> material;       // glTF index, or name
        int baseColorNoise = -1, metallicRoughnessNoise = -1;  // into the overlay's noises
        int normalNoise = -1;                                  // relief (output height)
        float normalScale = 1.0f;                              // its normalTexture.scale
        std::optional<glm::vec4> baseColorFactor;
        std::optional<float> metallicFactor, roughnessFactor;
        std::string field;  // "materials[i]", for messages
    };
    const std::vector<Assignment>& assignments() const { return assignments_; }

private:
    std::filesystem::path file_;
    std::vector<NoiseTexture> noises_;
    std::vector<Assignment> assignments_;
};

// load(file).apply(scene).
void applyNoiseOverlay(Scene& scene, const std::filesystem::path& file);

}  // namespace gabortrace
