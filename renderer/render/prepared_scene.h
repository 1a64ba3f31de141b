// A Scene made ready to render: textures, materials, surface reconstruction, the Embree
// BVH, the lights (with the environment: the one given, or the default sky when the scene
// has no light at all) and the camera, owned together so one object hands out the
// RenderContext of a render.
#pragma once

#include <memory>
#include <optional>

#include "geometry/camera.h"
#include "geometry/embree_scene.h"
#include "render/environment.h"
#include "render/integrator.h"
#include "render/lights.h"
#include "shading/material.h"
#include "geometry/surface.h"
#include "shading/textures.h"

namespace gabortrace {

// Whether the scene lights itself: a punctual light or an emissive material in use.
bool sceneHasLights(const Scene& scene);
// The two halves of that: a punctual light of non-zero power; an emissive material on a
// drawn mesh.
bool sceneHasPunctualLights(const Scene& scene);
bool sceneHasEmissiveSurfaces(const Scene& scene);

class PreparedScene {
public:
    // `scene` must outlive this object. Without `environment`, an unlit scene gets
    // Environment::defaultSky() and a lit one none.
    PreparedScene(const Scene& scene, std::optional<Environment> environment, const Camera& camera,
                  int width, int height, const EmbreeOptions& embree = {},
                  const MaterialOptions& materialOptions = {});

    RenderContext context() const;
    bool usesDefaultEnvironment() const { return defaultEnvironment_; }
    const EmbreeScene& embree() const { return *embree_; }
    const RenderCamera& camera() const { return camera_; }

private:
    const Scene& scene_;
    std::unique_ptr<TextureStore> textures_;
    std::unique_ptr<MaterialSystem> materials_;
    std::unique_ptr<SurfaceGeometry> geometry_;
    std::unique_ptr<EmbreeScene> embree_;
    std::optional<Environment> environment_;
    std::unique_ptr<LightSet> lights_;
    RenderCamera camera_;
    bool defaultEnvironment_ = false;
};

}  // namespace gabortrace
