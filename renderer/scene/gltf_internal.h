// Internals shared by the glTF loader's translation units (gltf_*.cpp); not installed.
// The loader runs in two passes: structural checks on the raw JSON (everything tinygltf
// would dereference, truncate or silently drop), then tinygltf's parse, then conversion
// of its Model into a Scene with the semantic checks (accessor ranges, types, values).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "scene/gltf_loader.h"
#include "scene/scene.h"

namespace gabortrace::gltf {

// What every stage needs: the file's name for messages, where external URIs resolve, and
// the warnings issued so far.
class Context {
public:
    Context(std::string file, std::filesystem::path baseDir, std::vector<std::string>* warnings)
        : file_(std::move(file)), baseDir_(std::move(baseDir)), warnings_(warnings) {}

    const std::string& file() const { return file_; }
    const std::filesystem::path& baseDir() const { return baseDir_; }

    // The names in the file's extensionsUsed (set by checkGltfJson): some extensions, such
    // as KHR_mesh_quantization, widen what plain fields may hold.
    void setExtensionsUsed(std::vector<std::string> names) { extensionsUsed_ = std::move(names); }
    const std::vector<std::string>& extensionsUsed() const { return extensionsUsed_; }
    bool uses(std::string_view extension) const {
        for (const auto& name : extensionsUsed_)
            if (name == extension) return true;
        return false;
    }

    // Throws SceneError "<file>: <field>: <problem>" (or "<file>: <problem>" if field is empty).
    [[noreturn]] void fail(std::string_view field, std::string_view problem) const;
    void warn(std::string_view message);
    // Issues the warning only the first time this key is seen.
    void warnOnce(std::string_view key, std::string_view message);

private:
    std::string file_;
    std::filesystem::path baseDir_;
    std::vector<std::string>* warnings_;
    std::vector<std::string> extensionsUsed_;
    std::set<std::string, std::less<>> warnedKeys_;
};

// ---- gltf_file.cpp: the container ----

// The file's bytes and where its JSON and (for .glb) BIN chunk are.
struct FileContents {
    std::vector<unsigned char> bytes;
    bool binary = false;
    std::size_t jsonOffset = 0, jsonLength = 0;
    bool hasBin = false;
    std::size_t binOffset = 0, binLength = 0;
};

// Reads the file and, for .glb, validates its header and chunk table.
FileContents readGltfFile(const Context& ctx, const std::filesystem::path& path);
nlohmann::json parseGltfJson(const Context& ctx, const FileContents& contents);
// The same container with its JSON replaced by `json` (a .glb keeps its BIN chunk).
FileContents withJson(const FileContents& contents, const std::string& json);

// ---- gltf_json_checks.cpp: pass 1 on the raw JSON ----

// Checks the document's structure: every index is an integer in range, every offset and
// length fits, buffers and images resolve (data URIs decode to byteLength bytes, files
// exist), required extensions are supported. Warns about used-but-unsupported extensions.
void checkGltfJson(Context& ctx, const nlohmann::json& doc, const FileContents& contents);

// Percent-decodes a URI's path and resolves it against the glTF's folder.
std::filesystem::path resolveUri(const Context& ctx, std::string_view uri);
bool isDataUri(std::string_view uri);

// ---- gltf_extensions.cpp ----

bool isSupportedExtension(std::string_view name);
// Extensions whose data is not read but whose files carry a plain fallback that is.
bool isFallbackExtension(std::string_view name);

// ---- gltf_accessors.cpp: pass 2, accessor decoding ----

// Which storages an attribute accepts (the glTF 2.0 attribute table).
enum Encoding : unsigned {
    kFloat = 1u << 0,    // FLOAT
    kUnorm8 = 1u << 1,   // normalized UNSIGNED_BYTE
    kUnorm16 = 1u << 2,  // normalized UNSIGNED_SHORT
    kSnorm8 = 1u << 3,   // normalized BYTE
    kSnorm16 = 1u << 4,  // normalized SHORT
    // Integer values read as they are (KHR_mesh_quantization's positions and texcoords).
    kInt8 = 1u << 5,    // BYTE
    kUint8 = 1u << 6,   // UNSIGNED_BYTE
    kInt16 = 1u << 7,   // SHORT
    kUint16 = 1u << 8,  // UNSIGNED_SHORT
};

struct AccessorRule {
    unsigned componentCounts;  // bit n set: n components allowed (SCALAR 1 .. VEC4 4, MAT4 16)
    unsigned encodings;        // Encoding bits
};

// An accessor decoded to floats: count elements of `components` values each.
struct FloatArray {
    std::vector<float> values;
    int components = 0;
    std::size_t count = 0;
};

// Validates accessor `index` (as used by `use`, e.g. "meshes[0].primitives[0].attributes.
// POSITION") against the rule and its bufferView and sparse storage, then decodes it.
// Non-finite values are an error.
FloatArray readFloatAccessor(const Context& ctx, const tinygltf::Model& model, int index,
                             std::string_view use, const AccessorRule& rule);
// Same for an index accessor: SCALAR UNSIGNED_BYTE/SHORT/INT, not normalized.
std::vector<std::uint32_t> readIndexAccessor(const Context& ctx, const tinygltf::Model& model,
                                             int index, std::string_view use);

// Elements an accessor without a bufferView may have: nothing bounds its size otherwise.
inline constexpr std::size_t kMaxElementsWithoutBufferView = std::size_t{1} << 24;

// ---- gltf_materials.cpp ----

// The image decoder handed to tinygltf: its stb_image decoder, with errors naming the image.
// It reads `limits` (which must outlive the parse) as its user data.
tinygltf::LoadImageDataFunction imageDecoder();

void loadImages(Context& ctx, tinygltf::Model& model, Scene& scene);
void loadTextures(Context& ctx, const tinygltf::Model& model, Scene& scene);
void loadMaterials(Context& ctx, const tinygltf::Model& model, Scene& scene);

// ---- gltf_meshopt.cpp, gltf_draco.cpp: compressed data, decoded before anything reads it ----
// Both leave plain buffers behind, so that the accessor checks below see decoded data like
// any other; corrupt data fails naming the JSON path of what holds it.

// EXT_meshopt_compression: buffers marked as its fallback (no uri of their own) cannot be
// given to tinygltf, which refuses a buffer without data. `doc` gets them replaced by a
// one-byte placeholder; returns their indices and declared lengths, for restoreFallbacks.
std::vector<std::pair<int, std::uint64_t>> stubMeshoptFallbacks(nlohmann::json& doc);
// A buffer the extension marks as its fallback (pass 1 lets it go without a uri).
bool isMeshoptFallbackBuffer(const nlohmann::json& buffer);
// Gives each stubbed buffer its declared length in zeros, before decoding fills it.
void restoreMeshoptFallbacks(const Context& ctx,
                             const std::vector<std::pair<int, std::uint64_t>>& fallbacks,
                             tinygltf::Model& model);
// Decodes every EXT_meshopt_compression bufferView into the bytes its plain fields name.
void decodeMeshoptViews(const Context& ctx, tinygltf::Model& model);

// tinygltf refuses an indices accessor without a bufferView, which is how Draco primitives
// have them: `doc` gets them pointed at bufferViews[0] for the parse; returns which, for
// restoreDracoIndexViews to undo on the parsed model.
std::vector<int> stubDracoIndexViews(nlohmann::json& doc);
void restoreDracoIndexViews(const std::vector<int>& stubbed, tinygltf::Model& model);

// Decodes every KHR_draco_mesh_compression primitive into a new buffer and points its
// accessors (attributes and indices) at it.
void decodeDracoPrimitives(const Context& ctx, tinygltf::Model& model);

// ---- gltf_meshes.cpp ----

// One morph target's deltas per vertex (empty: the target does not move that attribute).
struct MorphTarget {
    std::vector<glm::vec3> positions, normals, tangents;
};

// What posing a primitive needs beyond its Scene mesh: the vertices as the file gives them
// (before flat normals un-share them), its morph targets, joints and weights.
struct DeformablePrimitive {
    int sceneMesh = -1;  // the Scene mesh made from it
    std::string field;   // "meshes[m].primitives[p]", for messages
    Mesh base;           // normals empty when the file has none (flat ones follow posing)
    int tangentUvSet = -1;  // tangents generated after posing from this uv set; -1: none
    std::vector<MorphTarget> targets;
    // Up to two sets of four influences (JOINTS_0/WEIGHTS_0, JOINTS_1/WEIGHTS_1).
    std::vector<glm::vec4> joints[2], weights[2];
    int influenceSets = 0;
};

struct LoadedMeshes {
    // Per glTF mesh: the Scene mesh indices of its primitives (skipped primitives have none).
    std::vector<std::vector<int>> primitives;
    // Per glTF mesh: its primitives that have morph targets or skin attributes.
    std::vector<std::vector<DeformablePrimitive>> deformable;
    // Per glTF mesh: its default morph weights (mesh.weights, else zeros).
    std::vector<std::vector<float>> defaultWeights;
};

// Flat normals when the mesh has none, tangents from uv set tangentUvSet (>= 0) when it has
// none: the last step of converting a primitive, and of posing one.
void completeGeometry(Mesh& mesh, int tangentUvSet);

// Converts every triangle primitive, with the material `materialOf` chooses for it
// (KHR_materials_variants).
LoadedMeshes loadMeshes(Context& ctx, const tinygltf::Model& model, Scene& scene,
                        const std::function<int(int mesh, int primitive)>& materialOf);

// ---- gltf_skin.cpp ----

// Applies morph weights, then (when jointMatrices is not empty) linear blend skinning to a
// copy of the primitive's vertices; normals and tangents follow, flat normals and generated
// tangents are made afterwards. Fails naming `nodeField` when a joint index is out of range.
Mesh poseMesh(const Context& ctx, const DeformablePrimitive& prim, const std::vector<float>& weights,
              const std::vector<glm::mat4>& jointMatrices, const std::string& nodeField);

// The joint matrices of skins[skin] for the nodes' world transforms: world(joint) times its
// inverse bind matrix.
std::vector<glm::mat4> jointMatrices(const Context& ctx, const tinygltf::Model& model, int skin,
                                     const std::vector<glm::mat4>& nodeWorld);

// ---- gltf_animation.cpp ----

// A node's local transform as TRS (or its matrix, which animations cannot target) and its
// morph weights (empty: the mesh's defaults).
struct NodePose {
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};
    bool hasMatrix = false;
    glm::mat4 matrix{1.0f};
    std::vector<float> weights;

    glm::mat4 local() const;
};

// The index of the animation `selector` names (its name, else a decimal index); fails
// listing the file's animations when none matches.
int findAnimation(const Context& ctx, const tinygltf::Model& model, const std::string& selector);

// Overrides the poses of the nodes animations[animation] targets with its samplers' values
// at `time` seconds (clamped to each sampler's keys).
void applyAnimation(const Context& ctx, const tinygltf::Model& model, int animation, double time,
                    const LoadedMeshes& meshes, std::vector<NodePose>& poses);

// ---- gltf_catalogue.cpp ----

// Fills what `gabortrace info` lists: animations, variants, extensions.
void describeFile(const Context& ctx, const tinygltf::Model& model, SceneCatalogue& out);

// ---- gltf_variants.cpp ----

// The names of extensions.KHR_materials_variants.variants (empty without the extension).
std::vector<std::string> materialVariants(const Context& ctx, const tinygltf::Model& model);

// The material of each primitive (mesh, primitive index) under the variant named `variant`,
// or the file's own materials when it is empty; fails listing the variants when none has that
// name, and on malformed mappings.
std::function<int(int, int)> variantMaterials(const Context& ctx, const tinygltf::Model& model,
                                              const std::string& variant);

// ---- gltf_nodes.cpp ----

// Every node's rest pose (its own fields, checked).
std::vector<NodePose> restPoses(const Context& ctx, const tinygltf::Model& model);

// Walks the chosen scene's node forest, creating instances (posing skinned and morphed
// meshes), cameras and lights, and fills Scene::worldBounds. Refuses node graphs that are
// not a forest.
void placeNodes(Context& ctx, const tinygltf::Model& model, LoadedMeshes& meshes,
                const std::vector<NodePose>& poses, Scene& scene);

}  // namespace gabortrace::gltf
