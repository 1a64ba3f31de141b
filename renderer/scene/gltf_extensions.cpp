// The glTF extensions the loader understands. Adding one means adding its name here and
// reading it where its object lives (materials, textures, nodes); the loader refuses files
// that require anything else and warns about files that merely use something else.
#include <algorithm>

#include "gltf_internal.h"

namespace gabortrace {

const std::vector<std::string_view>& supportedGltfExtensions() {
    static const std::vector<std::string_view> kSupported = {
        "KHR_draco_mesh_compression",       // gltf_draco.cpp (decoded at load)
        "KHR_lights_punctual",              // gltf_nodes.cpp (lights placed by nodes)
        "KHR_materials_variants",           // gltf_variants.cpp (--variant)
        "KHR_mesh_quantization",            // gltf_meshes.cpp (integer attribute storages)
        "EXT_meshopt_compression",          // gltf_meshopt.cpp (decoded at load)
        "KHR_materials_emissive_strength",  // gltf_materials.cpp
        "KHR_materials_ior",                // gltf_materials.cpp (the dielectric's f0)
        "KHR_materials_specular",           // gltf_materials.cpp (its weight and f0 colour)
        "KHR_materials_clearcoat",          // gltf_materials.cpp (a coat layer in bsdf.h)
        "KHR_materials_unlit",              // gltf_materials.cpp (integrator.cpp shows it)
        "KHR_materials_transmission",       // gltf_materials.cpp (bsdf_transmission.h)
        "KHR_materials_volume",             // gltf_materials.cpp (integrator.cpp's absorption)
        "KHR_materials_sheen",              // gltf_materials.cpp (bsdf_sheen.h)
        "KHR_materials_anisotropy",         // gltf_materials.cpp (anisotropic GGX in bsdf.h)
        "KHR_materials_iridescence",        // gltf_materials.cpp (thin_film.h in bsdf.h)
        "KHR_texture_transform",            // gltf_materials.cpp (uv matrix per textureInfo)
        "GABORTRACE_gabor_noise",           // gltf_noise_extension.cpp (docs/gltf-extension.md)
    };
    return kSupported;
}

const std::vector<std::string_view>& gltfExtensionsReadThroughFallbacks() {
    // KHR_texture_basisu, EXT_texture_webp: their KTX2 and WebP images are not decoded;
    // textures use their PNG or JPEG `source` (gltf_materials.cpp). A file that requires one
    // has no such fallback.
    static const std::vector<std::string_view> kFallback = {"KHR_texture_basisu",
                                                            "EXT_texture_webp"};
    return kFallback;
}

namespace gltf {

bool isFallbackExtension(std::string_view name) {
    const auto& list = gltfExtensionsReadThroughFallbacks();
    return std::find(list.begin(), list.end(), name) != list.end();
}

bool isSupportedExtension(std::string_view name) {
    const auto& list = supportedGltfExtensions();
    return std::find(list.begin(), list.end(), name) != list.end();
}

}  // namespace gltf
}  // namespace gabortrace
