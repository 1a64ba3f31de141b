// What the explorer exports for the current settings: the noise as a definition of the glTF
// extension (docs/gltf-extension.md), an --overlay file putting it on one material slot, the
// extension snippet for a glTF, and the `gabortrace noise` / `render` command lines.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include "gabor/params.h"
#include "output/noise_request.h"

namespace gabortrace::explore {

// Where the look-dev puts the noise: a material (glTF index or name) and a slot.
struct MaterialTarget {
    std::variant<std::size_t, std::string> material = std::string("ground");
    std::string slot = "baseColorTexture";  // a key of scene/noise_json.h's kSlots
    double uvScale = 128.0;                 // noise units per uv unit
    // On normalTexture the noise is relief: output {"height": height} (bump height per sigma,
    // noise units) and the reference's scale, as glTF's normalTexture.scale.
    double height = 1.0;
    double normalScale = 1.0;
    bool relief() const { return slot == "normalTexture"; }
};

// How the page's colouring was given, to repeat it on a command line.
struct Colouring {
    std::optional<std::string> colormap, ramp;
};

// The definition: the parameters, uvScale, and an output mapping that shows what the page
// shows (its ramp's stops, converted from display to linear colours, or the grey range [0, 1]),
// or on normalTexture the relief's height.
nlohmann::json noiseDefinition(const gabor::GaborParams& params, const MaterialTarget& target,
                               const std::optional<ColorRamp>& ramp);

// {"noises": [definition], "materials": [{"material": ..., slot: {"noise": 0}}]} (on
// normalTexture the reference carries "scale" too)
nlohmann::json overlayDocument(const nlohmann::json& definition, const MaterialTarget& target);

// The glTF members to merge into a file: extensionsUsed, the extension with its noises, and
// the material's reference (on the material, without a fallback texture).
nlohmann::json extensionSnippet(const nlohmann::json& definition, const MaterialTarget& target);

std::string noiseCommandLine(const gabor::GaborParams& params, const NoiseImageSettings& image,
                             const Colouring& colouring);
std::string renderCommandLine(const std::string& scene, const std::string& overlayFile);

// A word quoted for a POSIX shell when it needs it.
std::string shellQuote(const std::string& word);

}  // namespace gabortrace::explore
