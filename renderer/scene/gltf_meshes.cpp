// glTF mesh primitives to Scene meshes: attributes decoded and cross-checked (counts,
// index range), strips and fans turned into triangle lists, normals and tangents generated
// where the file has none (mesh_generation.h).
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "scene/mesh_generation.h"
#include "gltf_internal.h"

namespace gabortrace::gltf {
namespace {

constexpr unsigned kVec2 = 1u << 2, kVec3 = 1u << 3, kVec4 = 1u << 4;
// The glTF 2.0 attribute table (without KHR_mesh_quantization).
constexpr AccessorRule kPositionRule{kVec3, kFloat};
constexpr AccessorRule kNormalRule{kVec3, kFloat};
constexpr AccessorRule kTangentRule{kVec4, kFloat};
constexpr AccessorRule kTexcoordRule{kVec2, kFloat | kUnorm8 | kUnorm16};
constexpr AccessorRule kColorRule{kVec3 | kVec4, kFloat | kUnorm8 | kUnorm16};

int attributeAccessor(const tinygltf::Primitive& prim, const char* name) {
    const auto it = prim.attributes.find(name);
    return it == prim.attributes.end() ? -1 : it->second;
}

// The glTF spec's triangle lists for TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN.
std::vector<std::uint32_t> triangleList(const Context& ctx, int mode,
                                        std::vector<std::uint32_t> v, const std::string& field) {
    const std::size_t n = v.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0)
            ctx.fail(field, fmt::format("{} vertices is not a multiple of 3 for TRIANGLES", n));
        return v;
    }
    if (n < 3)
        ctx.fail(field, fmt::format("{} vertices is fewer than the 3 a {} needs", n,
                                    mode == TINYGLTF_MODE_TRIANGLE_STRIP ? "TRIANGLE_STRIP"
                                                                          : "TRIANGLE_FAN"));
    std::vector<std::uint32_t> out;
    out.reserve((n - 2) * 3);
    for (std::size_t i = 0; i + 2 < n; ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            // p_i = {v_i, v_(i + 1 + i%2), v_(i + 2 - i%2)}: every other triangle flipped
            // so that all keep the strip's winding.
            out.insert(out.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
        } else {
            out.insert(out.end(), {v[i + 1], v[i + 2], v[0]});
        }
    }
    return out;
}

class PrimitiveConverter {
public:
    PrimitiveConverter(Context& ctx, const tinygltf::Model& model, const Scene& scene)
        : ctx_(ctx), model_(model), scene_(scene) {}

    Mesh convert(const tinygltf::Primitive& prim, int mode, const std::string& name,
                 const std::string& field) {
        prim_ = &prim;
        field_ = field;
        Mesh mesh;
        mesh.name = name;
        mesh.material = prim.material;

        const FloatArray pos = read("POSITION", kPositionRule).value();
        if (pos.count > std::numeric_limits<std::uint32_t>::max())
            ctx_.fail(field + ".attributes.POSITION",
                      fmt::format("{} vertices exceed 32-bit indexing", pos.count));
        vertexCount_ = pos.count;
        mesh.positions.resize(pos.count);
        for (std::size_t i = 0; i < pos.count; ++i)
            mesh.positions[i] = glm::vec3(pos.values[3 * i], pos.values[3 * i + 1],
                                          pos.values[3 * i + 2]);

        std::vector<std::uint32_t> sequence;
        if (prim.indices >= 0) {
            const std::string use = field + ".indices";
            sequence = readIndexAccessor(ctx_, model_, prim.indices, use);
            for (std::size_t i = 0; i < sequence.size(); ++i)
                if (sequence[i] >= pos.count)
                    ctx_.fail(fmt::format("accessors[{}]", prim.indices),
                              fmt::format("index {} (element {}) is not below the POSITION count "
                                          "{} ({})",
                                          sequence[i], i, pos.count, use));
        } else {
            sequence.resize(pos.count);
            for (std::size_t i = 0; i < pos.count; ++i)
                sequence[i] = static_cast<std::uint32_t>(i);
        }
        mesh.indices = triangleList(ctx_, mode, std::move(sequence), field);

        if (const auto normals = read("NORMAL", kNormalRule)) {
            mesh.normals.resize(vertexCount_);
            std::vector<glm::vec3> fallback;
            for (std::size_t i = 0; i < vertexCount_; ++i) {
                const glm::vec3 n(normals->values[3 * i], normals->values[3 * i + 1],
                                  normals->values[3 * i + 2]);
                const float len = glm::length(n);
                if (len > 0.0f && std::isfinite(len)) {
                    mesh.normals[i] = n / len;
                    continue;
                }
                if (fallback.empty()) fallback = areaWeightedNormals(mesh.positions, mesh.indices);
                mesh.normals[i] =
                    glm::length(fallback[i]) > 0.0f ? fallback[i] : glm::vec3(0, 0, 1);
            }
            if (const auto tangents = read("TANGENT", kTangentRule)) {
                mesh.tangents.resize(vertexCount_);
                for (std::size_t i = 0; i < vertexCount_ && !mesh.tangents.empty(); ++i) {
                    const float* t = &tangents->values[4 * i];
                    const glm::vec3 xyz(t[0], t[1], t[2]);
                    const float len = glm::length(xyz);
                    if (!(len > 0.0f) || !std::isfinite(len)) {
                        ctx_.warnOnce("zero-tangent",
                                      fmt::format("{}.attributes.TANGENT has zero-length vectors; "
                                                  "tangents are regenerated where needed",
                                                  field));
                        mesh.tangents.clear();
                        break;
                    }
                    mesh.tangents[i] = glm::vec4(xyz / len, t[3] < 0.0f ? -1.0f : 1.0f);
                }
            }
        }

        for (int set = 0; set < 2; ++set) {
            const std::string attr = fmt::format("TEXCOORD_{}", set);
            if (const auto uv = read(attr.c_str(), kTexcoordRule)) {
                mesh.texcoords[set].resize(vertexCount_);
                for (std::size_t i = 0; i < vertexCount_; ++i)
                    mesh.texcoords[set][i] = glm::vec2(uv->values[2 * i], uv->values[2 * i + 1]);
            }
        }
        if (const auto colors = read("COLOR_0", kColorRule)) {
            mesh.colors.resize(vertexCount_);
            const int c = colors->components;
            for (std::size_t i = 0; i < vertexCount_; ++i) {
                const float* v = &colors->values[static_cast<std::size_t>(c) * i];
                mesh.colors[i] = glm::vec4(v[0], v[1], v[2], c == 4 ? v[3] : 1.0f);
            }
        }

        if (mesh.normals.empty()) generateFlatNormals(mesh);  // also un-shares vertices
        checkMaterialUvSets(mesh);
        return mesh;
    }

private:
    // Decodes attribute `name` if the primitive has it; its count must match POSITION's.
    std::optional<FloatArray> read(const char* name, const AccessorRule& rule) {
        const int index = attributeAccessor(*prim_, name);
        if (index < 0) return std::nullopt;
        const std::string use = fmt::format("{}.attributes.{}", field_, name);
        FloatArray a = readFloatAccessor(ctx_, model_, index, use, rule);
        if (std::string_view(name) != "POSITION" && a.count != vertexCount_)
            ctx_.fail(fmt::format("accessors[{}]", index),
                      fmt::format("count {} differs from the POSITION count {} ({})", a.count,
                                  vertexCount_, use));
        return a;
    }

    // Generates tangents for a normal map, and warns about textures reading a uv set the
    // primitive lacks.
    void checkMaterialUvSets(Mesh& mesh) {
        if (mesh.material < 0) return;
        const Material& m = scene_.materials[static_cast<std::size_t>(mesh.material)];
        if (m.normalTexture.present() && mesh.tangents.empty())
            generateTangents(mesh, m.normalTexture.texCoord);
        const std::pair<const TextureRef*, const char*> refs[] = {
            {&m.baseColorTexture, "baseColorTexture"},
            {&m.metallicRoughnessTexture, "metallicRoughnessTexture"},
            {&m.normalTexture, "normalTexture"},
            {&m.occlusionTexture, "occlusionTexture"},
            {&m.emissiveTexture, "emissiveTexture"}};
        for (const auto& [ref, what] : refs)
            if (ref->present() && mesh.texcoords[ref->texCoord].empty())
                ctx_.warnOnce(fmt::format("uv:{}:{}", mesh.material, what),
                              fmt::format("{}: materials[{}].{} uses TEXCOORD_{}, which the "
                                          "primitive does not have",
                                          field_, mesh.material, what, ref->texCoord));
    }

    Context& ctx_;
    const tinygltf::Model& model_;
    const Scene& scene_;
    const tinygltf::Primitive* prim_ = nullptr;
    std::string field_;
    std::size_t vertexCount_ = 0;
};

}  // namespace

std::vector<std::vector<int>> loadMeshes(Context& ctx, const tinygltf::Model& model, Scene& scene) {
    std::vector<std::vector<int>> primitives(model.meshes.size());
    std::size_t skippedNonTriangles = 0;
    PrimitiveConverter converter(ctx, model, scene);
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        const tinygltf::Mesh& gm = model.meshes[m];
        for (std::size_t p = 0; p < gm.primitives.size(); ++p) {
            const tinygltf::Primitive& prim = gm.primitives[p];
            const std::string field = fmt::format("meshes[{}].primitives[{}]", m, p);
            const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
            if (mode == TINYGLTF_MODE_POINTS || mode == TINYGLTF_MODE_LINE ||
                mode == TINYGLTF_MODE_LINE_LOOP || mode == TINYGLTF_MODE_LINE_STRIP) {
                ++skippedNonTriangles;
                continue;
            }
            if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
                mode != TINYGLTF_MODE_TRIANGLE_FAN)
                ctx.fail(field + ".mode", fmt::format("{} is not a glTF primitive mode", mode));
            if (prim.material >= 0 &&
                static_cast<std::size_t>(prim.material) >= scene.materials.size())
                ctx.fail(field + ".material",
                         fmt::format("index {} out of range ({} materials)", prim.material,
                                     scene.materials.size()));
            if (attributeAccessor(prim, "POSITION") < 0) {
                ctx.warn(fmt::format("{} has no POSITION; skipped", field));
                continue;
            }
            if (!prim.targets.empty())
                ctx.warnOnce("morph-targets",
                             "morph targets are not supported; base geometry is rendered");
            std::string name = gm.name.empty() ? fmt::format("meshes[{}]", m) : gm.name;
            if (gm.primitives.size() > 1) name += fmt::format(".primitives[{}]", p);
            scene.meshes.push_back(converter.convert(prim, mode, name, field));
            primitives[m].push_back(static_cast<int>(scene.meshes.size() - 1));
        }
    }
    if (skippedNonTriangles > 0)
        ctx.warn(fmt::format("{} point/line primitive{} skipped: only triangles are rendered",
                             skippedNonTriangles, skippedNonTriangles == 1 ? "" : "s"));
    return primitives;
}

}  // namespace gabortrace::gltf
