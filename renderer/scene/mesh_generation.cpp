// Generated normals and tangents (see mesh_generation.h for the conventions).
#include "scene/mesh_generation.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace gabortrace {
namespace {

template <typename T>
void unshare(std::vector<T>& data, const std::vector<std::uint32_t>& indices) {
    if (data.empty()) return;
    std::vector<T> out;
    out.reserve(indices.size());
    for (std::uint32_t i : indices) out.push_back(data[i]);
    data = std::move(out);
}

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Angle of the triangle at corner p between the edges to a and b; 0 if an edge is empty.
float cornerAngle(glm::vec3 p, glm::vec3 a, glm::vec3 b) {
    const glm::vec3 u = a - p, v = b - p;
    const float lu = glm::length(u), lv = glm::length(v);
    if (!(lu > 0.0f) || !(lv > 0.0f)) return 0.0f;
    return std::acos(std::clamp(glm::dot(u, v) / (lu * lv), -1.0f, 1.0f));
}

// Some unit vector orthogonal to n (n unit length).
glm::vec3 anyOrthogonal(glm::vec3 n) {
    const glm::vec3 ref = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    return glm::normalize(ref - n * glm::dot(n, ref));
}

}  // namespace

void unshareVertices(Mesh& mesh) {
    std::vector<std::uint8_t> used(mesh.positions.size(), 0);
    bool shared = false;
    for (std::uint32_t i : mesh.indices) {
        if (used[i]) {
            shared = true;
            break;
        }
        used[i] = 1;
    }
    if (!shared) return;
    unshare(mesh.positions, mesh.indices);
    unshare(mesh.normals, mesh.indices);
    unshare(mesh.tangents, mesh.indices);
    unshare(mesh.texcoords[0], mesh.indices);
    unshare(mesh.texcoords[1], mesh.indices);
    unshare(mesh.colors, mesh.indices);
    for (std::size_t i = 0; i < mesh.indices.size(); ++i)
        mesh.indices[i] = static_cast<std::uint32_t>(i);
}

void generateFlatNormals(Mesh& mesh) {
    unshareVertices(mesh);
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0, 0, 1));
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1],
                            i2 = mesh.indices[t + 2];
        const glm::vec3 p0 = mesh.positions[i0];
        const glm::vec3 n = glm::cross(mesh.positions[i1] - p0, mesh.positions[i2] - p0);
        const float len = glm::length(n);
        const glm::vec3 unit = len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0, 0, 1);
        mesh.normals[i0] = mesh.normals[i1] = mesh.normals[i2] = unit;
    }
    mesh.generatedNormals = true;
}

std::vector<glm::vec3> areaWeightedNormals(std::span<const glm::vec3> positions,
                                           std::span<const std::uint32_t> indices) {
    std::vector<glm::vec3> sum(positions.size(), glm::vec3(0.0f));
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const std::uint32_t i0 = indices[t], i1 = indices[t + 1], i2 = indices[t + 2];
        const glm::vec3 n =
            glm::cross(positions[i1] - positions[i0], positions[i2] - positions[i0]);
        if (!finite(n)) continue;
        sum[i0] += n;
        sum[i1] += n;
        sum[i2] += n;
    }
    for (glm::vec3& n : sum) {
        const float len = glm::length(n);
        n = len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0.0f);
    }
    return sum;
}

bool generateTangents(Mesh& mesh, int texCoordSet) {
    if (texCoordSet < 0 || texCoordSet > 1) return false;
    const std::vector<glm::vec2>& uv = mesh.texcoords[texCoordSet];
    if (uv.size() != mesh.positions.size() || mesh.normals.size() != mesh.positions.size())
        return false;

    const std::size_t n = mesh.positions.size();
    std::vector<glm::vec3> tSum(n, glm::vec3(0.0f)), upSum(n, glm::vec3(0.0f));
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t idx[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
        const glm::vec3 p0 = mesh.positions[idx[0]];
        const glm::vec3 e1 = mesh.positions[idx[1]] - p0, e2 = mesh.positions[idx[2]] - p0;
        const glm::vec2 d1 = uv[idx[1]] - uv[idx[0]], d2 = uv[idx[2]] - uv[idx[0]];
        const float det = d1.x * d2.y - d2.x * d1.y;
        if (!(std::abs(det) > 1e-20f)) continue;
        // Solve e = dP/du * du + dP/dv * dv for both edges.
        const glm::vec3 dpdu = (e1 * d2.y - e2 * d1.y) / det;
        const glm::vec3 dpdv = (e2 * d1.x - e1 * d2.x) / det;
        const float lu = glm::length(dpdu), lv = glm::length(dpdv);
        if (!(lu > 0.0f) || !(lv > 0.0f) || !std::isfinite(lu) || !std::isfinite(lv)) continue;
        const glm::vec3 tangent = dpdu / lu, up = -dpdv / lv;
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = idx[c];
            const float w = cornerAngle(mesh.positions[v], mesh.positions[idx[(c + 1) % 3]],
                                        mesh.positions[idx[(c + 2) % 3]]);
            tSum[v] += w * tangent;
            upSum[v] += w * up;
        }
    }

    mesh.tangents.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
        const glm::vec3 normal = mesh.normals[v];
        glm::vec3 t = tSum[v] - normal * glm::dot(normal, tSum[v]);
        const float len = glm::length(t);
        t = len > 1e-12f && std::isfinite(len) ? t / len : anyOrthogonal(normal);
        const float w = glm::dot(glm::cross(normal, t), upSum[v]) < 0.0f ? -1.0f : 1.0f;
        mesh.tangents[v] = glm::vec4(t, w);
    }
    return true;
}

}  // namespace gabortrace
