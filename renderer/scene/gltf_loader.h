// Loading glTF 2.0 (.gltf with embedded or external resources, .glb) into a Scene. Every
// index, range and reference is checked before it is used; a bad file throws SceneError
// with one line naming the file and the field, and never crashes or half-fills a Scene.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>

#include "scene/scene.h"

namespace gabortrace {

// A file that cannot be loaded. what() is one line: "<file>: <field>: <problem>".
class SceneError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Limits on what a file may make the loader allocate.
struct GltfLoadOptions {
    // An image is refused from its header, before a pixel is decoded, when a side exceeds
    // maxImageSide or its decoded size (4 channels of 8 or 16 bits) exceeds maxImageBytes: a
    // 140 KB PNG can claim 20000 x 20000 pixels. 16384 x 16384 at 8 bits is exactly 1 GiB.
    // (`gabortrace render --max-image-side / --max-image-mib` change them.)
    int maxImageSide = 16384;
    std::uint64_t maxImageBytes = std::uint64_t{1} << 30;

    // The pose: animations[animation] (its name, or its index in decimal) at `time` seconds,
    // clamped to its keys. Empty: the file's static pose (node TRS, skins and morph weights).
    std::string animation;
    double time = 0.0;
    // KHR_materials_variants: the variant whose materials the primitives use; empty: the
    // file's default materials.
    std::string variant;
};

// Loads the default scene of a glTF file (its `scene`, else scenes[0], else every root
// node). What comes out, beyond scene.h's contract:
//  - one Mesh per triangle primitive (TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN, the
//    latter two converted to triangle lists); POINTS and LINES primitives are skipped
//    with one warning. Meshes come in glTF order (meshes[i].primitives[j]), all of them,
//    whether or not a node uses them.
//  - a primitive without NORMAL gets flat normals, as the glTF spec requires (its vertices
//    are un-shared for that, and any TANGENT it has is ignored, as the spec says);
//    a zero-length NORMAL is replaced by the area-weighted normal of its triangles.
//  - tangents are generated (mesh_generation.h) when the material has a normalTexture
//    and the primitive has no TANGENT.
//  - images are decoded to 4 channels (RGBA; alpha 1 where the file has none), 8 or 16
//    bits, row 0 at the top.
//  - materials, textures and images keep their glTF indices; Mesh::material -1 is the
//    glTF default material.
//  - cameras and lights are those placed by nodes, cameras ordered by their glTF index
//    (then node order), so a file whose cameras each sit on one node keeps their indices.
//  - skinned and morphed meshes are posed at load (options.animation and time, else the
//    static pose): an instance of a skinned mesh holds world-space vertices and an identity
//    transform; a posed mesh shown by one node replaces its glTF mesh, one shown by several
//    nodes gets a copy per node, appended after the glTF meshes.
//  - KHR_draco_mesh_compression and EXT_meshopt_compression data is decoded first and then
//    checked like plain accessors; KHR_mesh_quantization's storages are read as floats.
//  - warnings (unsupported extensions, once per name; skipped primitives, once) go to
//    Scene::warnings.
Scene loadGltf(const std::filesystem::path& file, const GltfLoadOptions& options = {});

// The glTF extensions this loader understands. A file that lists any other extension in
// extensionsRequired is refused; one it merely uses gets a warning and is loaded without.
const std::vector<std::string_view>& supportedGltfExtensions();

// Extensions a file may use without a warning because the loader reads their fallback
// (KHR_texture_basisu: the PNG/JPEG texture source); a file that requires one is refused.
const std::vector<std::string_view>& gltfExtensionsReadThroughFallbacks();

// KHR_texture_transform's uv matrix, T * R * S as the extension defines it (rotation in
// radians, counter-clockwise in uv space), for column vectors (u, v, 1): what
// TextureRef::uvTransform holds.
glm::mat3 textureTransformMatrix(glm::vec2 offset, float rotation, glm::vec2 scale);

}  // namespace gabortrace
