#include "render/prepared_scene.h"

namespace gabortrace {

bool sceneHasPunctualLights(const Scene& scene) {
    for (const Light& l : scene.lights) {
        if (l.intensity > 0.0f && (l.color.r > 0.0f || l.color.g > 0.0f || l.color.b > 0.0f)) {
            return true;
        }
    }
    return false;
}

bool sceneHasLights(const Scene& scene) {
    return sceneHasPunctualLights(scene) || sceneHasEmissiveSurfaces(scene);
}

bool sceneHasEmissiveSurfaces(const Scene& scene) {
    for (const Instance& inst : scene.instances) {
        if (inst.mesh < 0 || static_cast<std::size_t>(inst.mesh) >= scene.meshes.size()) continue;
        const int m = scene.meshes[inst.mesh].material;
        if (m < 0 || static_cast<std::size_t>(m) >= scene.materials.size()) continue;
        const glm::vec3 e = scene.materials[m].emissiveFactor * scene.materials[m].emissiveStrength;
        if (e.r > 0.0f || e.g > 0.0f || e.b > 0.0f) return true;
    }
    return false;
}

PreparedScene::PreparedScene(const Scene& scene, std::optional<Environment> environment,
                             const Camera& camera, int width, int height,
                             const EmbreeOptions& embree, const MaterialOptions& materialOptions)
    : scene_(scene), environment_(std::move(environment)), camera_(camera, width, height) {
    if (!environment_ && !sceneHasLights(scene)) {
        environment_ = Environment::defaultSky();
        defaultEnvironment_ = true;
    }
    textures_ = std::make_unique<TextureStore>(scene);
    materials_ = std::make_unique<MaterialSystem>(scene, *textures_, materialOptions);
    geometry_ = std::make_unique<SurfaceGeometry>(scene);
    const MaterialSystem* materials = materials_.get();
    const SurfaceGeometry* geometry = geometry_.get();
    embree_ = std::make_unique<EmbreeScene>(
        scene, embree,
        [materials, geometry](std::uint32_t instance, std::uint32_t primitive, float u, float v) {
            return materials->opacity(*geometry, instance, primitive, u, v);
        });
    lights_ = std::make_unique<LightSet>(scene, *geometry_, *materials_,
                                         environment_ ? &*environment_ : nullptr);
}

RenderContext PreparedScene::context() const {
    return {scene_, *embree_, *geometry_, *materials_, *lights_, camera_};
}

}  // namespace gabortrace
