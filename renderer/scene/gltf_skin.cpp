// Posing a primitive: morph targets (weighted deltas of positions, normals and tangents), then
// linear blend skinning with up to eight influences, as the glTF 2.0 specification defines
// them (section 3.7.3 and 3.8). Normals go through the blended matrix's inverse transpose.
#include <cmath>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>

#include "gltf_internal.h"

namespace gabortrace::gltf {
namespace {

constexpr AccessorRule kInverseBindRule{1u << 16, kFloat};

void applyMorph(const DeformablePrimitive& prim, const std::vector<float>& weights, Mesh& mesh) {
    for (std::size_t k = 0; k < prim.targets.size() && k < weights.size(); ++k) {
        const float w = weights[k];
        if (w == 0.0f) continue;
        const MorphTarget& t = prim.targets[k];
        for (std::size_t v = 0; v < t.positions.size(); ++v)
            mesh.positions[v] += w * t.positions[v];
        for (std::size_t v = 0; v < t.normals.size(); ++v)
            mesh.normals[v] += w * t.normals[v];
        for (std::size_t v = 0; v < t.tangents.size(); ++v)
            mesh.tangents[v] += glm::vec4(w * t.tangents[v], 0.0f);
    }
}

glm::vec3 normalizedOr(glm::vec3 v, glm::vec3 fallback) {
    const float len = glm::length(v);
    return len > 0.0f && std::isfinite(len) ? v / len : fallback;
}

void applySkin(const Context& ctx, const DeformablePrimitive& prim,
               const std::vector<glm::mat4>& joints, const std::string& nodeField, Mesh& mesh) {
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        glm::mat4 m(0.0f);
        float total = 0.0f;
        for (int set = 0; set < prim.influenceSets; ++set) {
            for (int k = 0; k < 4; ++k) {
                const float w = prim.weights[set][v][k];
                if (w == 0.0f) continue;
                const float j = prim.joints[set][v][k];
                if (!(j >= 0.0f) || j >= static_cast<float>(joints.size()))
                    ctx.fail(nodeField,
                             fmt::format("{}.attributes.JOINTS_{} vertex {} names joint {}, but "
                                         "the node's skin has {} joints",
                                         prim.field, set, v, j, joints.size()));
                m += w * joints[static_cast<std::size_t>(j)];
                total += w;
            }
        }
        // Exporters round weights; the specification requires them to sum to 1, so divide
        // by the sum. A vertex no joint moves keeps its place relative to the skeleton root
        // (there is no other transform the specification lets it have).
        if (!(total > 0.0f)) continue;
        m /= total;
        mesh.positions[v] = glm::vec3(m * glm::vec4(mesh.positions[v], 1.0f));
        const glm::mat3 linear(m);
        if (!mesh.normals.empty()) {
            const glm::mat3 normalMatrix = glm::transpose(glm::inverse(linear));
            mesh.normals[v] = normalizedOr(normalMatrix * mesh.normals[v], mesh.normals[v]);
        }
        if (!mesh.tangents.empty()) {
            const glm::vec3 t = glm::vec3(mesh.tangents[v]);
            mesh.tangents[v] = glm::vec4(normalizedOr(linear * t, t), mesh.tangents[v].w);
        }
    }
}

}  // namespace

Mesh poseMesh(const Context& ctx, const DeformablePrimitive& prim,
              const std::vector<float>& weights, const std::vector<glm::mat4>& jointMatrices,
              const std::string& nodeField) {
    Mesh mesh = prim.base;
    applyMorph(prim, weights, mesh);
    for (auto& n : mesh.normals)
        n = normalizedOr(n, glm::vec3(0.0f, 0.0f, 1.0f));
    for (auto& t : mesh.tangents)
        t = glm::vec4(normalizedOr(glm::vec3(t), glm::vec3(1.0f, 0.0f, 0.0f)), t.w);
    if (!jointMatrices.empty()) applySkin(ctx, prim, jointMatrices, nodeField, mesh);
    for (std::size_t v = 0; v < mesh.positions.size(); ++v)
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(mesh.positions[v][k]))
                ctx.fail(nodeField, fmt::format("posing {} gives vertex {} a non-finite position",
                                                prim.field, v));
    completeGeometry(mesh, prim.tangentUvSet);
    return mesh;
}

std::vector<glm::mat4> jointMatrices(const Context& ctx, const tinygltf::Model& model, int skin,
                                     const std::vector<glm::mat4>& nodeWorld) {
    const tinygltf::Skin& s = model.skins[static_cast<std::size_t>(skin)];
    const std::string field = fmt::format("skins[{}]", skin);
    if (s.joints.empty()) ctx.fail(field + ".joints", "is empty");
    std::vector<glm::mat4> inverseBind(s.joints.size(), glm::mat4(1.0f));
    if (s.inverseBindMatrices >= 0) {
        const FloatArray a = readFloatAccessor(ctx, model, s.inverseBindMatrices,
                                               field + ".inverseBindMatrices", kInverseBindRule);
        if (a.count < s.joints.size())
            ctx.fail(field + ".inverseBindMatrices",
                     fmt::format("has {} matrices for {} joints", a.count, s.joints.size()));
        for (std::size_t j = 0; j < s.joints.size(); ++j)
            inverseBind[j] = glm::make_mat4(&a.values[16 * j]);
    }
    std::vector<glm::mat4> out(s.joints.size());
    for (std::size_t j = 0; j < s.joints.size(); ++j) {
        const int node = s.joints[j];
        if (node < 0 || static_cast<std::size_t>(node) >= nodeWorld.size())
            ctx.fail(fmt::format("{}.joints[{}]", field, j),
                     fmt::format("index {} out of range ({} nodes)", node, nodeWorld.size()));
        out[j] = nodeWorld[static_cast<std::size_t>(node)] * inverseBind[j];
    }
    return out;
}

}  // namespace gabortrace::gltf
