// The material system's reading of KHR_materials_ior, _specular and _clearcoat: the f0 colour
// and weights it hands the BSDF, from factors times the channels the extensions name (specular
// in A, specularColor sRGB, clearcoat in R, its roughness in G), and the coat's normal.
#include <gtest/gtest.h>

#include <cmath>

#include "expect_vec_near.h"
#include "shading/material.h"

namespace gabortrace {
namespace {

// One 1 x 1 RGBA texture of `texel` and the glTF default material, at a point facing +z.
struct OneTexel {
    Scene scene;
    SurfacePoint sp;

    explicit OneTexel(glm::u8vec4 texel) {
        Image image;
        image.name = "texel";
        image.width = image.height = 1;
        image.channels = 4;
        image.data = {texel.r, texel.g, texel.b, texel.a};
        scene.images.push_back(image);
        Texture texture;
        texture.image = 0;
        scene.textures.push_back(texture);
        scene.materials.emplace_back();
        sp.material = 0;
        sp.uv[0] = glm::vec2(0.5f);
    }
    Material& material() { return scene.materials[0]; }
    TextureRef texture() const {
        TextureRef ref;
        ref.texture = 0;
        return ref;
    }
    ShadingInputs evaluate(const MaterialOptions& options = {}) const {
        const TextureStore textures(scene);
        return MaterialSystem(scene, textures, options).evaluate(sp);
    }
};

TEST(MaterialLayers, DefaultsAreTheGltfDielectric) {
    const OneTexel t(glm::u8vec4(255));
    const ShadingInputs s = t.evaluate();
    EXPECT_EQ(s.specularF0, glm::vec3(0.04f));  // exactly: the image tests rely on it
    EXPECT_EQ(s.specularWeight, 1.0f);
    EXPECT_EQ(s.clearcoat, 0.0f);
}

TEST(MaterialLayers, IorAndSpecularGiveTheF0ColourAndWeight) {
    for (float ior : {0.0f, 1.0f, 1.33f, 2.4f}) {
        OneTexel t(glm::u8vec4(255, 255, 255, 128));  // specular texture alpha ~0.5
        t.material().ior = ior;
        t.material().specularFactor = 0.8f;
        t.material().specularColorFactor = glm::vec3(3.0f, 1.0f, 0.5f);
        t.material().specularTexture = t.texture();
        const ShadingInputs s = t.evaluate();
        const float r2 = std::pow((ior - 1.0f) / (ior + 1.0f), 2.0f);
        EXPECT_VEC_NEAR(s.specularF0, glm::min(r2 * glm::vec3(3.0f, 1.0f, 0.5f), glm::vec3(1.0f)),
                        1e-6f);
        EXPECT_NEAR(s.specularWeight, 0.8f * 128.0f / 255.0f, 1e-5f) << "ior " << ior;
    }
    // specularColorTexture is sRGB: 188 decodes to about 0.5.
    OneTexel t(glm::u8vec4(188, 255, 0, 255));
    t.material().specularColorTexture = t.texture();
    const ShadingInputs s = t.evaluate();
    EXPECT_NEAR(s.specularF0.r, 0.04f * 0.5029f, 1e-4f);
    EXPECT_NEAR(s.specularF0.g, 0.04f, 1e-6f);
    EXPECT_NEAR(s.specularF0.b, 0.0f, 1e-6f);
    // Clay shading has no specular at all.
    MaterialOptions clay;
    clay.diffuseOnly = true;
    EXPECT_EQ(t.evaluate(clay).specularWeight, 0.0f);
}

TEST(MaterialLayers, ClearcoatReadsRedAndGreenAndKeepsTheUnmappedNormal) {
    OneTexel t(glm::u8vec4(102, 51, 255, 255));  // R 0.4, G 0.2
    t.material().clearcoatFactor = 0.5f;
    t.material().clearcoatTexture = t.texture();
    t.material().clearcoatRoughnessFactor = 0.9f;
    t.material().clearcoatRoughnessTexture = t.texture();
    // A base normal map tilts the base, not the coat (it has no clearcoatNormalTexture).
    t.material().normalTexture = t.texture();
    t.sp.tangent = glm::vec4(1, 0, 0, 1);
    const ShadingInputs s = t.evaluate();
    EXPECT_NEAR(s.clearcoat, 0.5f * 0.4f, 1e-6f);
    EXPECT_NEAR(s.clearcoatRoughness, 0.9f * 0.2f, 1e-6f);
    EXPECT_GT(glm::length(s.normal - t.sp.shadingNormal), 0.1f);
    EXPECT_EQ(s.clearcoatNormal, t.sp.shadingNormal);
    // Its own normal texture tilts it as normalTexture tilts the base.
    t.material().clearcoatNormalTexture = t.texture();
    const ShadingInputs mapped = t.evaluate();
    EXPECT_VEC_NEAR(mapped.clearcoatNormal, mapped.normal, 1e-6f);
}

}  // namespace
}  // namespace gabortrace
