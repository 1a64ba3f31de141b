#include "shading/textures.h"

#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace gabortrace {
namespace {

float srgbToLinear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// Serves one gabortrace::Image to the ImageCache. The image and the encoding travel in the
// configuration spec that ImageCache::add_file keeps and passes to every open(), so the
// reader needs no global registry.
class MemoryImageInput final : public OIIO::ImageInput {
public:
    const char* format_name() const override { return "gabortrace-memory"; }

    bool open(const std::string& name, OIIO::ImageSpec& /*newspec*/) override {
        errorfmt("{}: in-memory texture opened without its configuration", name);
        return false;
    }

    bool open(const std::string& name, OIIO::ImageSpec& newspec,
              const OIIO::ImageSpec& config) override {
        const OIIO::ParamValue* p = config.find_attribute("gabortrace:image", OIIO::TypeDesc::PTR);
        if (!p) return open(name, newspec);
        image_ = *static_cast<const Image* const*>(p->data());
        srgb_ = config.get_int_attribute("gabortrace:srgb", 0) != 0;
        if (!image_ || image_->width <= 0 || image_->height <= 0 || image_->channels <= 0) {
            errorfmt("{}: empty image", name);
            return false;
        }
        OIIO::TypeDesc type = image_->bitsPerChannel == 8    ? OIIO::TypeDesc::UINT8
                              : image_->bitsPerChannel == 16 ? OIIO::TypeDesc::UINT16
                                                             : OIIO::TypeDesc::FLOAT;
        if (srgb_) type = OIIO::TypeDesc::FLOAT;
        m_spec = OIIO::ImageSpec(image_->width, image_->height, image_->channels, type);
        if (image_->channels == 2 || image_->channels == 4)
            m_spec.alpha_channel = image_->channels - 1;
        if (srgb_ && image_->bitsPerChannel == 8) {
            for (int i = 0; i < 256; ++i)
                lut_[i] = srgbToLinear(static_cast<float>(i) / 255.0f);
        }
        newspec = m_spec;
        return true;
    }

    bool close() override {
        image_ = nullptr;
        return true;
    }

    bool read_native_scanline(int subimage, int miplevel, int y, int /*z*/, void* data) override {
        if (!image_ || subimage != 0 || miplevel != 0 || y < 0 || y >= image_->height) return false;
        const int nc = image_->channels;
        const std::size_t rowValues = static_cast<std::size_t>(image_->width) * nc;
        const std::size_t bytesPerValue = static_cast<std::size_t>(image_->bitsPerChannel) / 8;
        const std::uint8_t* row = image_->data.data() + y * rowValues * bytesPerValue;
        if (!srgb_) {
            std::memcpy(data, row, rowValues * bytesPerValue);
            return true;
        }
        auto* out = static_cast<float*>(data);
        // Alpha is linear in glTF; only colour channels are decoded.
        const int alpha = m_spec.alpha_channel;
        for (std::size_t i = 0; i < rowValues; ++i) {
            float v;
            if (image_->bitsPerChannel == 8) {
                v = static_cast<int>(i % nc) == alpha ? row[i] / 255.0f : lut_[row[i]];
            } else {
                if (image_->bitsPerChannel == 16) {
                    std::uint16_t s;
                    std::memcpy(&s, row + 2 * i, 2);
                    v = s / 65535.0f;
                } else {
                    std::memcpy(&v, row + 4 * i, 4);
                }
                if (static_cast<int>(i % nc) != alpha) v = srgbToLinear(v);
            }
            out[i] = v;
        }
        return true;
    }

private:
    const Image* image_ = nullptr;
    bool srgb_ = false;
    std::array<float, 256> lut_{};
};

OIIO::ImageInput* createMemoryInput() {
    return new MemoryImageInput;
}

OIIO::TextureOpt::Wrap toOiio(WrapMode m) {
    switch (m) {
        case WrapMode::Repeat:
            return OIIO::TextureOpt::WrapPeriodic;
        case WrapMode::ClampToEdge:
            return OIIO::TextureOpt::WrapClamp;
        case WrapMode::MirroredRepeat:
            return OIIO::TextureOpt::WrapMirror;
    }
    return OIIO::TextureOpt::WrapPeriodic;
}

}  // namespace

struct TextureStore::Impl {
    struct Entry {
        OIIO::TextureSystem::TextureHandle* handle[2] = {nullptr, nullptr};  // linear, sRGB
        int channels = 0;
        OIIO::TextureOpt options;
    };
    OIIO::TextureSystem* ts = nullptr;
    std::vector<Entry> entries;
};

TextureStore::TextureStore(const Scene& scene) : impl_(std::make_unique<Impl>()) {
    impl_->ts = OIIO::TextureSystem::create(/*shared=*/false);
    if (!impl_->ts) throw std::runtime_error("cannot create an OpenImageIO TextureSystem");
    OIIO::ImageCache* cache = impl_->ts->imagecache();
    cache->attribute("automip", 1);
    cache->attribute("autotile", 64);
    cache->attribute("max_memory_MB", 1024.0f);

    const std::string prefix =
        "gabortrace-memory:" + std::to_string(reinterpret_cast<std::uintptr_t>(this));
    impl_->entries.resize(scene.textures.size());
    for (std::size_t t = 0; t < scene.textures.size(); ++t) {
        const Texture& tex = scene.textures[t];
        Impl::Entry& e = impl_->entries[t];
        e.options.swrap = toOiio(tex.sampler.wrapS);
        e.options.twrap = toOiio(tex.sampler.wrapT);
        e.options.interpmode = tex.sampler.nearestMag ? OIIO::TextureOpt::InterpClosest
                                                      : OIIO::TextureOpt::InterpBilinear;
        e.options.fill = 1.0f;  // missing alpha is opaque
        if (tex.image < 0 || static_cast<std::size_t>(tex.image) >= scene.images.size()) continue;
        const Image* img = &scene.images[tex.image];
        if (img->width <= 0 || img->height <= 0 || img->channels <= 0) continue;
        e.channels = img->channels;
        for (int srgb = 0; srgb < 2; ++srgb) {
            const OIIO::ustring name(prefix + "/image" + std::to_string(tex.image) +
                                     (srgb ? "/srgb" : "/linear"));
            OIIO::ImageSpec config;
            config.attribute("gabortrace:image", OIIO::TypeDesc::PTR, &img);
            config.attribute("gabortrace:srgb", srgb);
            cache->add_file(name, createMemoryInput, &config);
            e.handle[srgb] = impl_->ts->get_texture_handle(name);
        }
    }
}

TextureStore::~TextureStore() {
    if (impl_ && impl_->ts) OIIO::TextureSystem::destroy(impl_->ts, /*teardown_imagecache=*/true);
}

glm::vec4 TextureStore::lookup(int texture, glm::vec2 uv, ColorEncoding encoding,
                               const glm::mat2& uvJacobian) const {
    if (texture < 0 || static_cast<std::size_t>(texture) >= impl_->entries.size()) {
        return glm::vec4(1.0f);
    }
    const Impl::Entry& e = impl_->entries[texture];
    OIIO::TextureSystem::TextureHandle* h = e.handle[encoding == ColorEncoding::Srgb ? 1 : 0];
    if (!h) return glm::vec4(1.0f);
    OIIO::TextureOpt opt = e.options;  // the lookup may write to it
    float rgba[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    const int nc = std::min(e.channels, 4);
    float res[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    if (!impl_->ts->texture(h, impl_->ts->get_perthread_info(), opt, uv.x, uv.y, uvJacobian[0].x,
                            uvJacobian[0].y, uvJacobian[1].x, uvJacobian[1].y, nc, res)) {
        (void)impl_->ts->geterror();
        return glm::vec4(1.0f, 0.0f, 1.0f, 1.0f);  // magenta marks a failed lookup
    }
    switch (nc) {
        case 1:
            rgba[0] = rgba[1] = rgba[2] = res[0];
            break;
        case 2:
            rgba[0] = rgba[1] = rgba[2] = res[0];
            rgba[3] = res[1];
            break;
        case 3:
            rgba[0] = res[0];
            rgba[1] = res[1];
            rgba[2] = res[2];
            break;
        default:
            for (int c = 0; c < 4; ++c)
                rgba[c] = res[c];
            break;
    }
    return {rgba[0], rgba[1], rgba[2], rgba[3]};
}

}  // namespace gabortrace
