// Internal to the renderer (not installed): reading GABORTRACE_gabor_noise JSON, shared by the
// glTF extension (gltf_noise_extension.cpp) and the --overlay file (overlay.cpp) so that a
// definition means, and fails, the same in both. Every error is a SceneError
// "<file>: <field path>: <problem>".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/scene.h"
#include "texture/noise_texture.h"

namespace gabortrace::noisejson {

inline constexpr std::string_view kExtensionName = "GABORTRACE_gabor_noise";

// The material slots a noise can stand in for, with the key that names each in JSON.
// The material inputs noise may drive: the core metallic-roughness textures, the normal texture
// (relief only: output {"height": h}, docs/relief.md), and of the material extensions those
// where a pattern makes sense (a noise-masked transmission, a patterned sheen colour, a coat
// whose roughness varies). All but Normal take the colour outputs only.
enum class Slot {
    BaseColor,
    MetallicRoughness,
    Normal,
    Transmission,
    SheenColor,
    ClearcoatRoughness
};
inline constexpr Slot kSlots[] = {Slot::BaseColor,  Slot::MetallicRoughness,
                                  Slot::Normal,     Slot::Transmission,
                                  Slot::SheenColor, Slot::ClearcoatRoughness};
std::string_view slotKey(Slot slot);  // "baseColorTexture", ..., "clearcoatRoughnessTexture"
// The material extension whose object holds the slot's textureInfo ("KHR_materials_sheen"), or
// empty for pbrMetallicRoughness's and the material's own normalTexture.
std::string_view slotExtension(Slot slot);
// Every slot key, for messages: "baseColorTexture, ... and clearcoatRoughnessTexture".
std::string slotList();
TextureRef& slotRef(Material& material, Slot slot);

class Reader {
public:
    explicit Reader(std::string file) : file_(std::move(file)) {}
    const std::string& file() const { return file_; }

    [[noreturn]] void fail(std::string_view field, std::string_view problem) const;

    // A noise definition object (docs/gltf-extension.md), fully validated.
    NoiseTexture definition(const nlohmann::json& value, const std::string& path) const;
    // The array of definitions at `path` (an array of objects).
    std::vector<NoiseTexture> definitions(const nlohmann::json& value,
                                          const std::string& path) const;
    // A reference object {"noise": i}: returns i after checking it against `noiseCount`
    // definitions listed at `arrayPath`.
    int reference(const nlohmann::json& value, const std::string& path, std::size_t noiseCount,
                  std::string_view arrayPath) const;
    // The same for the normal slot, which also takes "scale" (as glTF's normalTexture.scale, a
    // finite number; 1 when absent): {"noise": i, "scale": s}.
    int normalReference(const nlohmann::json& value, const std::string& path,
                        std::size_t noiseCount, std::string_view arrayPath, float& scale) const;

    // Fails on any key of `object` outside `allowed` (plus "extensions" and "extras", which
    // glTF allows on every object; "extensions" must be an object).
    void onlyKeys(const nlohmann::json& object, const std::string& path,
                  std::initializer_list<std::string_view> allowed) const;
    void requireObject(const nlohmann::json& value, const std::string& path) const;

private:
    std::string file_;
};

// Points a material slot at noise `index` of scene.noises: the noise replaces any texture
// there (TextureRef::texture becomes -1) and reads its definition's uv set. The normal slot
// keeps `scale` (normalTexture.scale, or the reference's).
void bindNoise(Scene& scene, std::size_t material, Slot slot, int index, float scale = 1.0f);
// Fails (one line naming the noise and the slot) where the noise's output does not fit the
// slot: relief (output height) on a colour slot, or a colour output on normalTexture.
void requireSlotOutput(const Scene& scene, const Reader& reader, std::size_t material, Slot slot,
                       const NoiseTexture& noise, const std::string& noiseField);

// Fails (one line naming the noise, the material and the mesh) where a mesh drawn with
// `material` lacks what `noise` reads there: the uv set of a uv-space noise, or TANGENT for
// surface noise oriented by "tangent". Such noise would be constant, or undefined, on the mesh.
// `noiseField` is the JSON path of the definition (e.g. "noises[2]").
void requireMeshInputs(const Scene& scene, const Reader& reader, std::size_t material, Slot slot,
                       const NoiseTexture& noise, const std::string& noiseField);

std::string describe(const nlohmann::json& value);
std::string member(const std::string& path, std::string_view key);
std::string element(const std::string& path, std::size_t index);

}  // namespace gabortrace::noisejson
