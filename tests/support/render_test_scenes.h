// Scenes built in code for the renderer's tests (spheres, planes, cameras), and a helper
// that renders one into a Film, so tests need no files.
#pragma once

#include <cmath>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include "render/film.h"
#include "render/prepared_scene.h"
#include "render/render.h"
#include "scene/scene.h"

namespace gabortrace::testing {

// A UV sphere with smooth normals and (u, v) = (longitude, latitude) texture coordinates.
inline Mesh makeSphere(float radius, int segments = 96, int rings = 48, int material = -1) {
    Mesh m;
    m.name = "sphere";
    m.material = material;
    for (int r = 0; r <= rings; ++r) {
        const float theta = 3.14159265f * static_cast<float>(r) / rings;
        for (int s = 0; s <= segments; ++s) {
            const float phi = 2.0f * 3.14159265f * static_cast<float>(s) / segments;
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                              -std::sin(theta) * std::sin(phi));
            m.positions.push_back(radius * n);
            m.normals.push_back(n);
            m.texcoords[0].push_back(
                {static_cast<float>(s) / segments, static_cast<float>(r) / rings});
        }
    }
    const int row = segments + 1;
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            const std::uint32_t a = r * row + s, b = a + 1, c = a + row, d = c + 1;
            if (r > 0) m.indices.insert(m.indices.end(), {a, c, b});
            if (r < rings - 1) m.indices.insert(m.indices.end(), {b, c, d});
        }
    }
    return m;
}

// A square in the y = 0 plane facing +Y, side 2 * half, uv in metres.
inline Mesh makePlane(float half, int material = -1) {
    Mesh m;
    m.name = "plane";
    m.material = material;
    m.positions = {{-half, 0, -half}, {-half, 0, half}, {half, 0, half}, {half, 0, -half}};
    m.normals.assign(4, glm::vec3(0, 1, 0));
    m.texcoords[0] = {{-half, -half}, {-half, half}, {half, half}, {half, -half}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

inline int addMaterial(Scene& scene, glm::vec3 baseColor, float metallic, float roughness) {
    Material mat;
    mat.baseColorFactor = glm::vec4(baseColor, 1.0f);
    mat.metallicFactor = metallic;
    mat.roughnessFactor = roughness;
    scene.materials.push_back(mat);
    return static_cast<int>(scene.materials.size()) - 1;
}

inline void addInstance(Scene& scene, Mesh mesh, const glm::mat4& toWorld = glm::mat4(1.0f)) {
    scene.meshes.push_back(std::move(mesh));
    Instance inst;
    inst.mesh = static_cast<int>(scene.meshes.size()) - 1;
    inst.objectToWorld = toWorld;
    scene.instances.push_back(inst);
}

inline void computeBounds(Scene& scene) {
    Bounds b;
    for (const Instance& inst : scene.instances) {
        for (const glm::vec3& p : scene.meshes[inst.mesh].positions) {
            const glm::vec3 w(inst.objectToWorld * glm::vec4(p, 1.0f));
            b.lo = glm::min(b.lo, w);
            b.hi = glm::max(b.hi, w);
        }
    }
    scene.worldBounds = b;
}

// A perspective camera at `eye` looking at `target` with +Y up.
inline Camera lookAt(glm::vec3 eye, glm::vec3 target, float yfov) {
    Camera c;
    c.yfov = yfov;
    const glm::vec3 back = glm::normalize(eye - target);
    const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), back));
    const glm::vec3 up = glm::cross(back, right);
    c.cameraToWorld =
        glm::mat4(glm::vec4(right, 0), glm::vec4(up, 0), glm::vec4(back, 0), glm::vec4(eye, 1));
    return c;
}

struct TestRender {
    std::vector<float> pixels;  // Film::channelNames() layout
    RenderStats stats;
    int width = 0, height = 0;
    float at(int x, int y, int channel) const {
        return pixels[(static_cast<std::size_t>(y) * width + x) * Film::channelNames().size() +
                      channel];
    }
};

inline TestRender render(const Scene& scene, std::optional<Environment> env, const Camera& camera,
                         RenderSettings settings, const MaterialOptions& materials = {},
                         const EmbreeOptions& embree = {}) {
    PreparedScene prepared(scene, std::move(env), camera, settings.width, settings.height, embree,
                           materials);
    TestRender out;
    const Film film = renderImage(prepared.context(), settings, nullptr, nullptr, &out.stats);
    out.pixels = film.resolve();
    out.width = film.window().width();
    out.height = film.window().height();
    return out;
}

}  // namespace gabortrace::testing
