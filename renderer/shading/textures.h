// Image textures of a Scene through OpenImageIO's TextureSystem (tiled cache, MIP levels
// generated on demand). The loader's decoded pixels are served to the cache by an in-memory
// ImageInput, once as stored and once sRGB-decoded (for base colour and emissive), so no
// file is written and the cache can evict and re-read tiles freely.
#pragma once

#include <memory>

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "scene/scene.h"

namespace gabortrace {

enum class ColorEncoding { Linear, Srgb };

class TextureStore {
public:
    explicit TextureStore(const Scene& scene);  // `scene` must outlive this object
    ~TextureStore();
    TextureStore(const TextureStore&) = delete;
    TextureStore& operator=(const TextureStore&) = delete;

    // RGBA of texture `texture` (index into Scene::textures) at glTF uv (origin at the
    // image's top-left), with the texture's sampler. Grey images give grey RGB; images
    // without alpha give alpha 1. uvJacobian (d(uv)/d(pixel), columns x and y) is the
    // footprint OIIO filters over (dsdx, dtdx, dsdy, dtdy); zero = the finest level.
    glm::vec4 lookup(int texture, glm::vec2 uv, ColorEncoding encoding,
                     const glm::mat2& uvJacobian = glm::mat2(0.0f)) const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace gabortrace
