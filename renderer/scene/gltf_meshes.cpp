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
constexpr unsigned kAnyInt = kInt8 | kUint8 | kInt16 | kUint16;
constexpr unsigned kAnyNorm = kSnorm8 | kUnorm8 | kSnorm16 | kUnorm16;

// The glTF 2.0 attribute table, and the storages KHR_mesh_quantization adds to it (only for
// files that list the extension, as the extension requires).
struct AttributeRules {
    AccessorRule position, normal, tangent, texcoord, color;
    // Morph target deltas (TANGENT deltas are VEC3).
    AccessorRule positionDelta, normalDelta, tangentDelta;
};

constexpr AttributeRules kPlainRules{
    {kVec3, kFloat},
    {kVec3, kFloat},
    {kVec4, kFloat},
    {kVec2, kFloat | kUnorm8 | kUnorm16},
    {kVec3 | kVec4, kFloat | kUnorm8 | kUnorm16},
    {kVec3, kFloat},
    {kVec3, kFloat},
    {kVec3, kFloat},
};

constexpr AttributeRules kQuantizedRules{
    {kVec3, kFloat | kAnyInt | kAnyNorm},
    {kVec3, kFloat | kSnorm8 | kSnorm16},
    {kVec4, kFloat | kSnorm8 | kSnorm16},
    {kVec2, kFloat | kAnyInt | kAnyNorm},
    {kVec3 | kVec4, kFloat | kUnorm8 | kUnorm16},
    {kVec3, kFloat | kInt8 | kInt16 | kSnorm8 | kSnorm16},
    {kVec3, kFloat | kSnorm8 | kSnorm16},
    {kVec3, kFloat | kSnorm8 | kSnorm16},
};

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

constexpr AccessorRule kJointsRule{kVec4, kUint8 | kUint16};
constexpr AccessorRule kWeightsRule{kVec4, kFloat | kUnorm8 | kUnorm16};

std::vector<glm::vec3> toVec3(const FloatArray& a) {
    std::vector<glm::vec3> out(a.count);
    for (std::size_t i = 0; i < a.count; ++i)
        out[i] = glm::vec3(a.values[3 * i], a.values[3 * i + 1], a.values[3 * i + 2]);
    return out;
}

std::vector<glm::vec4> toVec4(const FloatArray& a) {
    std::vector<glm::vec4> out(a.count);
    for (std::size_t i = 0; i < a.count; ++i)
        out[i] = glm::vec4(a.values[4 * i], a.values[4 * i + 1], a.values[4 * i + 2],
                           a.values[4 * i + 3]);
    return out;
}

class PrimitiveConverter {
public:
    PrimitiveConverter(Context& ctx, const tinygltf::Model& model, const Scene& scene)
        : ctx_(ctx),
          model_(model),
          scene_(scene),
          rules_(ctx.uses("KHR_mesh_quantization") ? kQuantizedRules : kPlainRules) {}

    // The Scene mesh of a primitive; `deformable` receives what posing it needs when it has
    // morph targets or skin attributes (and is left alone otherwise).
    Mesh convert(const tinygltf::Primitive& prim, int mode, int material, const std::string& name,
                 const std::string& field, std::optional<DeformablePrimitive>& deformable) {
        prim_ = &prim;
        field_ = field;
        Mesh mesh;
        mesh.name = name;
        mesh.material = material;

        const FloatArray pos = read("POSITION", rules_.position).value();
        if (pos.count > std::numeric_limits<std::uint32_t>::max())
            ctx_.fail(field + ".attributes.POSITION",
                      fmt::format("{} vertices exceed 32-bit indexing", pos.count));
        vertexCount_ = pos.count;
        mesh.positions = toVec3(pos);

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

        if (const auto normals = read("NORMAL", rules_.normal)) {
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
            if (const auto tangents = read("TANGENT", rules_.tangent)) {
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
            if (const auto uv = read(attr.c_str(), rules_.texcoord)) {
                mesh.texcoords[set].resize(vertexCount_);
                for (std::size_t i = 0; i < vertexCount_; ++i)
                    mesh.texcoords[set][i] = glm::vec2(uv->values[2 * i], uv->values[2 * i + 1]);
            }
        }
        if (const auto colors = read("COLOR_0", rules_.color)) {
            mesh.colors.resize(vertexCount_);
            const int c = colors->components;
            for (std::size_t i = 0; i < vertexCount_; ++i) {
                const float* v = &colors->values[static_cast<std::size_t>(c) * i];
                mesh.colors[i] = glm::vec4(v[0], v[1], v[2], c == 4 ? v[3] : 1.0f);
            }
        }

        const int tangentUvSet = tangentSource(mesh);
        warnAboutMissingUvSets(mesh);
        if (!prim.targets.empty() || attributeAccessor(prim, "JOINTS_0") >= 0) {
            DeformablePrimitive d;
            d.field = field;
            d.tangentUvSet = tangentUvSet;
            readTargets(prim, mesh, d);
            readInfluences(d);
            d.base = mesh;
            deformable = std::move(d);
        }
        completeGeometry(mesh, tangentUvSet);
        return mesh;
    }

private:
    // Decodes attribute `name` if the primitive has it; its count must match POSITION's.
    std::optional<FloatArray> read(const char* name, const AccessorRule& rule) {
        const int index = attributeAccessor(*prim_, name);
        if (index < 0) return std::nullopt;
        return readChecked(index, fmt::format("{}.attributes.{}", field_, name), rule,
                           std::string_view(name) != "POSITION");
    }

    FloatArray readChecked(int index, const std::string& use, const AccessorRule& rule,
                           bool matchCount) {
        FloatArray a = readFloatAccessor(ctx_, model_, index, use, rule);
        if (matchCount && a.count != vertexCount_)
            ctx_.fail(fmt::format("accessors[{}]", index),
                      fmt::format("count {} differs from the POSITION count {} ({})", a.count,
                                  vertexCount_, use));
        return a;
    }

    void readTargets(const tinygltf::Primitive& prim, const Mesh& mesh, DeformablePrimitive& d) {
        for (std::size_t k = 0; k < prim.targets.size(); ++k) {
            MorphTarget target;
            const auto& attrs = prim.targets[k];
            const auto delta = [&](const char* name, const AccessorRule& rule,
                                   std::vector<glm::vec3>& out) {
                const auto it = attrs.find(name);
                if (it == attrs.end()) return;
                const std::string use = fmt::format("{}.targets[{}].{}", field_, k, name);
                out = toVec3(readChecked(it->second, use, rule, true));
            };
            delta("POSITION", rules_.positionDelta, target.positions);
            // Deltas of attributes the primitive lacks move nothing (flat normals are
            // recomputed from the morphed positions).
            if (!mesh.normals.empty()) delta("NORMAL", rules_.normalDelta, target.normals);
            if (!mesh.tangents.empty()) delta("TANGENT", rules_.tangentDelta, target.tangents);
            d.targets.push_back(std::move(target));
        }
    }

    void readInfluences(DeformablePrimitive& d) {
        for (int set = 0; set < 2; ++set) {
            const std::string joints = fmt::format("JOINTS_{}", set);
            const std::string weights = fmt::format("WEIGHTS_{}", set);
            const bool hasJoints = attributeAccessor(*prim_, joints.c_str()) >= 0;
            const bool hasWeights = attributeAccessor(*prim_, weights.c_str()) >= 0;
            if (!hasJoints && !hasWeights) break;
            if (hasJoints != hasWeights)
                ctx_.fail(fmt::format("{}.attributes", field_),
                          fmt::format("{} without {}", hasJoints ? joints : weights,
                                      hasJoints ? weights : joints));
            d.joints[set] = toVec4(*read(joints.c_str(), kJointsRule));
            d.weights[set] = toVec4(*read(weights.c_str(), kWeightsRule));
            d.influenceSets = set + 1;
        }
    }

    // The uv set tangents are generated from: the normal map's, when the file gives none.
    int tangentSource(const Mesh& mesh) const {
        if (mesh.material < 0 || !mesh.tangents.empty()) return -1;
        const Material& m = scene_.materials[static_cast<std::size_t>(mesh.material)];
        if (m.normalTexture.present()) return m.normalTexture.texCoord;
        if (m.clearcoatNormalTexture.present()) return m.clearcoatNormalTexture.texCoord;
        // KHR_materials_anisotropy's direction lives in the tangent frame.
        if (m.anisotropyStrength > 0.0f)
            return m.anisotropyTexture.present() ? m.anisotropyTexture.texCoord : 0;
        return -1;
    }

    void warnAboutMissingUvSets(const Mesh& mesh) {
        if (mesh.material < 0) return;
        const Material& m = scene_.materials[static_cast<std::size_t>(mesh.material)];
        const std::pair<const TextureRef*, const char*> refs[] = {
            {&m.baseColorTexture, "baseColorTexture"},
            {&m.metallicRoughnessTexture, "metallicRoughnessTexture"},
            {&m.normalTexture, "normalTexture"},
            {&m.occlusionTexture, "occlusionTexture"},
            {&m.emissiveTexture, "emissiveTexture"},
            {&m.specularTexture, "extensions.KHR_materials_specular.specularTexture"},
            {&m.specularColorTexture, "extensions.KHR_materials_specular.specularColorTexture"},
            {&m.clearcoatTexture, "extensions.KHR_materials_clearcoat.clearcoatTexture"},
            {&m.clearcoatRoughnessTexture,
             "extensions.KHR_materials_clearcoat.clearcoatRoughnessTexture"},
            {&m.clearcoatNormalTexture,
             "extensions.KHR_materials_clearcoat.clearcoatNormalTexture"}};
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
    const AttributeRules& rules_;
    const tinygltf::Primitive* prim_ = nullptr;
    std::string field_;
    std::size_t vertexCount_ = 0;
};

}  // namespace

void completeGeometry(Mesh& mesh, int tangentUvSet) {
    if (mesh.normals.empty()) generateFlatNormals(mesh);  // also un-shares vertices
    if (tangentUvSet >= 0 && mesh.tangents.empty()) generateTangents(mesh, tangentUvSet);
}

LoadedMeshes loadMeshes(Context& ctx, const tinygltf::Model& model, Scene& scene,
                        const std::function<int(int mesh, int primitive)>& materialOf) {
    LoadedMeshes out;
    out.primitives.resize(model.meshes.size());
    out.deformable.resize(model.meshes.size());
    out.defaultWeights.resize(model.meshes.size());
    std::size_t skippedNonTriangles = 0;
    PrimitiveConverter converter(ctx, model, scene);
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        const tinygltf::Mesh& gm = model.meshes[m];
        const std::string meshField = fmt::format("meshes[{}]", m);
        // Every primitive of a mesh has as many targets as the mesh has weights.
        const std::size_t targets = gm.primitives.empty() ? 0 : gm.primitives[0].targets.size();
        for (std::size_t p = 0; p < gm.primitives.size(); ++p)
            if (gm.primitives[p].targets.size() != targets)
                ctx.fail(fmt::format("{}.primitives[{}].targets", meshField, p),
                         fmt::format("has {} morph targets, primitives[0] {}: a mesh's primitives "
                                     "must have the same number",
                                     gm.primitives[p].targets.size(), targets));
        if (!gm.weights.empty() && gm.weights.size() != targets)
            ctx.fail(meshField + ".weights",
                     fmt::format("has {} weights for {} morph targets", gm.weights.size(),
                                 targets));
        auto& weights = out.defaultWeights[m];
        weights.assign(targets, 0.0f);
        for (std::size_t k = 0; k < gm.weights.size(); ++k) {
            if (!std::isfinite(gm.weights[k]) ||
                std::abs(gm.weights[k]) > std::numeric_limits<float>::max())
                ctx.fail(meshField + ".weights", "is not a finite float");
            weights[k] = static_cast<float>(gm.weights[k]);
        }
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
            const int material = materialOf(static_cast<int>(m), static_cast<int>(p));
            if (material >= 0 && static_cast<std::size_t>(material) >= scene.materials.size())
                ctx.fail(field + ".material",
                         fmt::format("index {} out of range ({} materials)", material,
                                     scene.materials.size()));
            if (attributeAccessor(prim, "POSITION") < 0) {
                ctx.warn(fmt::format("{} has no POSITION; skipped", field));
                continue;
            }
            std::string name = gm.name.empty() ? fmt::format("meshes[{}]", m) : gm.name;
            if (gm.primitives.size() > 1) name += fmt::format(".primitives[{}]", p);
            std::optional<DeformablePrimitive> deformable;
            scene.meshes.push_back(converter.convert(prim, mode, material, name, field,
                                                     deformable));
            const int index = static_cast<int>(scene.meshes.size() - 1);
            out.primitives[m].push_back(index);
            if (deformable) {
                deformable->sceneMesh = index;
                out.deformable[m].push_back(std::move(*deformable));
            }
        }
    }
    if (skippedNonTriangles > 0)
        ctx.warn(fmt::format("{} point/line primitive{} skipped: only triangles are rendered",
                             skippedNonTriangles, skippedNonTriangles == 1 ? "" : "s"));
    return out;
}

}  // namespace gabortrace::gltf
