// The renderer's scene: what a glTF 2.0 file describes, decoded, checked and in plain
// arrays, with no tinygltf types left. The loader (gltf_loader.h) fills it; the tracer
// (Embree), materials and lights read it. Units and conventions are glTF's: metres,
// right-handed, +Y up, cameras looking down -Z, linear colour except where noted.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "texture/noise_texture.h"

namespace gabortrace {

// A decoded image: 8- or 16-bit unsigned or 32-bit float samples, row 0 at the top.
struct Image {
    std::string name;               // image name, or its URI, or "image[i]"
    int width = 0, height = 0, channels = 0;
    int bitsPerChannel = 8;         // 8, 16 or 32 (float)
    std::vector<std::uint8_t> data; // width * height * channels * bitsPerChannel / 8 bytes
};

enum class WrapMode { Repeat, ClampToEdge, MirroredRepeat };

struct Sampler {
    WrapMode wrapS = WrapMode::Repeat, wrapT = WrapMode::Repeat;
    bool nearestMag = false;  // magFilter NEAREST
};

// A glTF texture: one image and how it is sampled.
struct Texture {
    int image = -1;
    Sampler sampler;
};

// A material's reference to a texture, with its UV set and KHR_texture_transform.
struct TextureRef {
    int texture = -1;  // index into Scene::textures; -1 = none
    int texCoord = 0;  // TEXCOORD_n
    // KHR_texture_transform as a 3x3 affine map of uv (column-major, glm): identity if absent.
    glm::mat3 uvTransform{1.0f};
    float scale = 1.0f;  // normalTexture.scale or occlusionTexture.strength
    // Index into Scene::noises (GABORTRACE_gabor_noise, or an --overlay); -1 = none. A noise
    // replaces the texture: texture is then -1, texCoord the noise's own, uvTransform identity.
    int noise = -1;

    bool present() const { return texture >= 0; }
};

enum class AlphaMode { Opaque, Mask, Blend };

struct Material {
    std::string name;
    glm::vec4 baseColorFactor{1.0f};
    float metallicFactor = 1.0f;
    float roughnessFactor = 1.0f;
    glm::vec3 emissiveFactor{0.0f};
    float emissiveStrength = 1.0f;  // KHR_materials_emissive_strength
    TextureRef baseColorTexture;          // sRGB-encoded
    TextureRef metallicRoughnessTexture;  // B = metallic, G = roughness
    TextureRef normalTexture;
    TextureRef occlusionTexture;
    TextureRef emissiveTexture;  // sRGB-encoded
    // KHR_materials_ior and KHR_materials_specular: the dielectric's f0 is
    // min(((ior - 1) / (ior + 1))^2 specularColor, 1), and specular scales its f0 and f90.
    float ior = 1.5f;
    float specularFactor = 1.0f;
    TextureRef specularTexture;  // A = specular
    glm::vec3 specularColorFactor{1.0f};
    TextureRef specularColorTexture;  // sRGB-encoded
    // KHR_materials_clearcoat: a dielectric coat (ior 1.5) over the material; 0 = none.
    float clearcoatFactor = 0.0f;
    TextureRef clearcoatTexture;  // R = clearcoat
    float clearcoatRoughnessFactor = 0.0f;
    TextureRef clearcoatRoughnessTexture;  // G = clearcoat roughness
    TextureRef clearcoatNormalTexture;     // scale as normalTexture's
    // KHR_materials_transmission: the share of the dielectric that lets light through.
    float transmissionFactor = 0.0f;
    TextureRef transmissionTexture;  // R = transmission
    // KHR_materials_volume: a thickness above 0 makes the mesh a closed volume (refracting, and
    // absorbing over the distance travelled inside: Beer-Lambert with attenuationColor reached
    // at attenuationDistance); 0 (or no extension) a thin sheet.
    float thicknessFactor = 0.0f;
    TextureRef thicknessTexture;  // G = thickness; read by rasterisers, validated only here
    float attenuationDistance = std::numeric_limits<float>::infinity();
    glm::vec3 attenuationColor{1.0f};
    // KHR_materials_sheen: a Charlie sheen over the material; colour 0 = none.
    glm::vec3 sheenColorFactor{0.0f};
    TextureRef sheenColorTexture;  // sRGB-encoded RGB
    float sheenRoughnessFactor = 0.0f;
    TextureRef sheenRoughnessTexture;  // A = sheen roughness
    // KHR_materials_anisotropy: the base's specular lobes rougher along a direction of the
    // tangent frame, rotated by anisotropyRotation (radians, counter-clockwise from the tangent).
    float anisotropyStrength = 0.0f;
    float anisotropyRotation = 0.0f;
    TextureRef anisotropyTexture;  // RG = direction in [-1, 1] (tangent frame), B = strength
    // KHR_materials_iridescence: a thin dielectric film over the base; factor 0 = none. The
    // thickness (nm) is mix(minimum, maximum, the texture's G), the maximum without a texture.
    float iridescenceFactor = 0.0f;
    TextureRef iridescenceTexture;  // R = iridescence
    float iridescenceIor = 1.3f;
    float iridescenceThicknessMinimum = 100.0f;
    float iridescenceThicknessMaximum = 400.0f;
    TextureRef iridescenceThicknessTexture;  // G = thickness between minimum and maximum
    // KHR_materials_unlit: the surface shows its base colour (and alpha) and scatters no light.
    bool unlit = false;
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;
    bool doubleSided = false;
};

// One triangle primitive of a glTF mesh, in its own (object) space. Optional attributes are
// empty when the file does not provide them (normals are always filled: generated flat if
// absent, as glTF requires, with the triangles' vertices un-shared for it).
struct Mesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec4> tangents;  // xyz + handedness w; empty unless provided or generated
    std::vector<glm::vec2> texcoords[2];
    std::vector<glm::vec4> colors;    // COLOR_0 as RGBA (alpha 1 when the file gives RGB)
    std::vector<std::uint32_t> indices;  // three per triangle, always present
    int material = -1;                   // -1 = the glTF default material
    bool generatedNormals = false;

    std::size_t triangleCount() const { return indices.size() / 3; }
};

// A mesh placed in the world by a node; several instances may share one mesh.
struct Instance {
    int mesh = -1;
    glm::mat4 objectToWorld{1.0f};
    std::string nodeName;
};

struct Camera {
    enum class Type { Perspective, Orthographic } type = Type::Perspective;
    std::string name;
    float yfov = 0.8f;         // radians (perspective)
    float aspectRatio = 0.0f;  // 0 = take it from the image resolution
    float xmag = 1.0f, ymag = 1.0f;  // half extents (orthographic)
    float znear = 0.01f;
    glm::mat4 cameraToWorld{1.0f};  // node transform; the camera looks down its -Z
};

// KHR_lights_punctual. Intensity is in the extension's units (candela for point and spot,
// lux for directional).
struct Light {
    enum class Type { Point, Spot, Directional } type = Type::Point;
    std::string name;
    glm::vec3 color{1.0f};
    float intensity = 1.0f;
    float range = 0.0f;  // 0 = infinite
    float innerConeAngle = 0.0f, outerConeAngle = 0.7853982f;
    glm::vec3 position{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f};  // world direction the light points along
};

// The largest world coordinate a scene may have (vertices after their node transforms,
// cameras, lights). Embree asserts on rays whose origin or direction exceeds 1.8e18
// (FLT_LARGE); the default camera stands about 4.4 scene radii from the centre, so 1e16
// leaves a wide margin, and float still resolves such a scene relative to its size.
inline constexpr float kMaxWorldCoordinate = 1e16f;

struct Bounds {
    glm::vec3 lo{1e30f}, hi{-1e30f};
    bool empty() const { return lo.x > hi.x; }
    void extend(glm::vec3 p);
    void extend(const Bounds& b);
    glm::vec3 center() const { return 0.5f * (lo + hi); }  // meaningless when empty()
    glm::vec3 diagonal() const { return hi - lo; }         // meaningless when empty()
};

// What a file offers beyond the pose and variant that were loaded (`gabortrace info`).
struct AnimationInfo {
    std::string name;
    float duration = 0.0f;  // the latest key time of its samplers (their inputs' max)
    std::size_t channels = 0;
};

struct SceneCatalogue {
    std::vector<AnimationInfo> animations;
    std::vector<std::string> variants;        // KHR_materials_variants names
    std::vector<std::string> extensionsUsed;  // as the file lists them
    std::vector<std::string> extensionsRequired;
};

struct Scene {
    std::filesystem::path source;  // the file it came from
    std::vector<Mesh> meshes;
    std::vector<Instance> instances;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Image> images;
    std::vector<NoiseTexture> noises;  // Gabor noise textures, referenced by TextureRef::noise
    std::vector<Camera> cameras;
    std::vector<Light> lights;
    std::vector<std::string> warnings;  // one line each, already naming the file
    Bounds worldBounds;                 // of every instance's triangles
    SceneCatalogue catalogue;
};

}  // namespace gabortrace
