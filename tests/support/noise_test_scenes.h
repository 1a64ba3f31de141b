// Test helper: the small glTF pieces the noise tests (extension, overlay, surface spaces) build
// their scenes from, so each test edits one field of a shared valid file.
#pragma once

#include <optional>

#include <nlohmann/json.hpp>

#include "shading/material.h"
#include "texture/noise_texture.h"
#include "gltf_test_builder.h"
#include "render_test_scenes.h"

namespace gabortrace::test {

// A 1x1 grey PNG: a fallback texture other viewers can show.
inline constexpr const char* kGreyPng =
    "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAIAAACQd1PeAAAADElEQVR42mPYs2cPAARsAjVd"
    "Ee8gAAAAAElFTkSuQmCC";
inline constexpr const char* kNoiseExtension = "GABORTRACE_gabor_noise";

// Adds the accessors of a unit quad in the XY plane (normal +Z; TEXCOORD_0 = (x, y) when
// `withUv`) and returns the primitive, without a material.
inline nlohmann::json addUnitQuad(GltfBuilder& b, bool withUv = true) {
    const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, "VEC3", 3);
    const int nrm = b.addFloats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
    const int idx = b.addIndices({0, 1, 2, 0, 2, 3});
    nlohmann::json attributes = {{"POSITION", pos}, {"NORMAL", nrm}};
    if (withUv) attributes["TEXCOORD_0"] = b.addFloats({0, 0, 1, 0, 1, 1, 0, 1}, "VEC2", 2);
    return {{"attributes", attributes}, {"indices", idx}};
}

// Two meshes sharing that quad, with materials 0 and 1, the second moved by (2, 0, 0).
inline void addTwoQuads(GltfBuilder& b, bool withUv = true) {
    nlohmann::json prim = addUnitQuad(b, withUv);
    prim["material"] = 0;
    b.addMesh(prim);
    prim["material"] = 1;
    b.addMesh(prim);
    b.addNode({{"mesh", 0}});
    b.addNode({{"mesh", 1}, {"translation", {2, 0, 0}}});
    b.doc["scenes"] = {{{"nodes", {0, 1}}}};
    b.doc["scene"] = 0;
}

// The first-hit albedo (the noise texel times the base colour factor) of `scene` seen by
// `camera`: a width x height render with spp samples per pixel, on one thread, noise filtered
// as `filter` says.
inline testing::TestRender renderAlbedo(const Scene& scene, const Camera& camera, int width,
                                        int height, int spp, TextureFilter filter) {
    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.spp = spp;
    settings.integrator = IntegratorKind::Albedo;
    settings.threads = 1;
    MaterialOptions options;
    options.textureFilter = filter;
    return testing::render(scene, std::nullopt, camera, settings, options);
}

}  // namespace gabortrace::test
