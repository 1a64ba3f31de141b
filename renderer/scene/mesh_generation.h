// Vertex data generated for meshes that lack it: flat normals for glTF primitives without
// NORMAL (the glTF spec requires flat ones) and tangent frames for normal mapping when the
// file has no TANGENT.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "scene/scene.h"

namespace gabortrace {

// Gives every triangle its own three vertices, copying every attribute, so that per-vertex
// data can differ between faces. Does nothing when no vertex is used twice.
void unshareVertices(Mesh& mesh);

// Sets each vertex's normal to its triangle's geometric normal, normalize((p1-p0) x (p2-p0))
// (counter-clockwise front faces, as in glTF), un-sharing vertices first. A degenerate
// triangle gets +Z: it has no area, so no ray can hit it. Marks generatedNormals.
void generateFlatNormals(Mesh& mesh);

// Per-vertex sum of the face normals (p1-p0) x (p2-p0) of the triangles using the vertex,
// which weights each face by its area, normalised; zero for a vertex no triangle with
// area touches.
std::vector<glm::vec3> areaWeightedNormals(std::span<const glm::vec3> positions,
                                           std::span<const std::uint32_t> indices);

// Tangents for normal mapping through texcoords[texCoordSet], in the spirit of MikkTSpace:
// each triangle's dP/du, and its dP/dv for handedness, accumulated per vertex weighted by
// the triangle's angle at that vertex, then made orthogonal to the vertex normal. w is
// chosen so that cross(normal, tangent) * w points along decreasing v, which is "up" (+Y)
// in a glTF normal map (uv origin at the image's top-left). Triangles with degenerate uvs
// contribute nothing; a vertex left without a tangent gets an arbitrary one orthogonal to
// its normal. Vertices shared across a uv mirror seam get an averaged frame (MikkTSpace
// would split them). Returns false, changing nothing, if the mesh has no such uv set.
bool generateTangents(Mesh& mesh, int texCoordSet);

}  // namespace gabortrace
