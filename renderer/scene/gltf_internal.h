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

    // Throws SceneError "<file>: <field>: <problem>" (or "<file>: <problem>" if field is empty).
    [[noreturn]] void fail(std::string_view field, std::string_view problem) const;
    void warn(std::string_view message);
    // Issues the warning only the first time this key is seen.
    void warnOnce(std::string_view key, std::string_view message);

private:
    std::string file_;
    std::filesystem::path baseDir_;
    std::vector<std::string>* warnings_;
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

// ---- gltf_accessors.cpp: pass 2, accessor decoding ----

// Which storages an attribute accepts (the glTF 2.0 attribute table).
enum Encoding : unsigned {
    kFloat = 1u << 0,    // FLOAT
    kUnorm8 = 1u << 1,   // normalized UNSIGNED_BYTE
    kUnorm16 = 1u << 2,  // normalized UNSIGNED_SHORT
    kSnorm8 = 1u << 3,   // normalized BYTE
    kSnorm16 = 1u << 4,  // normalized SHORT
};

struct AccessorRule {
    unsigned componentCounts;  // bit n set: n components allowed (SCALAR 1 .. VEC4 4)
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

// ---- gltf_meshes.cpp ----

// Converts every triangle primitive; returns, per glTF mesh, the Scene mesh indices of its
// primitives (skipped primitives have none).
std::vector<std::vector<int>> loadMeshes(Context& ctx, const tinygltf::Model& model, Scene& scene);

// ---- gltf_nodes.cpp ----

// Walks the chosen scene's node forest, creating instances, cameras and lights, and fills
// Scene::worldBounds. Refuses node graphs that are not a forest.
void placeNodes(Context& ctx, const tinygltf::Model& model,
                const std::vector<std::vector<int>>& meshPrimitives, Scene& scene);

}  // namespace gabortrace::gltf
