// glTF images, samplers, textures and materials (pbrMetallicRoughness, normal, occlusion,
// emissive with KHR_materials_emissive_strength, alpha modes; KHR_materials_ior, _specular,
// _clearcoat, _transmission, _volume, _sheen, _anisotropy, _iridescence, _unlit), and
// KHR_texture_transform as a uv matrix per texture reference.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include <fmt/format.h>
#include <stb_image.h>

#include "gltf_internal.h"
#include "noise_json.h"

namespace gabortrace::gltf {
namespace {

const tinygltf::Value* findExtension(const tinygltf::ExtensionMap& map, const char* name) {
    const auto it = map.find(name);
    return it == map.end() ? nullptr : &it->second;
}

double finiteNumber(const Context& ctx, double v, const std::string& field) {
    if (!std::isfinite(v)) ctx.fail(field, "is not a finite number");
    return v;
}

// Factors are specified in [0, 1]: values just outside (rounding in exporters) are clamped,
// others refused, as the Khronos validator does (core and extension factors alike).
float unitFactor(const Context& ctx, double v, const std::string& field) {
    finiteNumber(ctx, v, field);
    if (v < -1e-4 || v > 1.0 + 1e-4) ctx.fail(field, fmt::format("{} is outside [0, 1]", v));
    return static_cast<float>(std::clamp(v, 0.0, 1.0));
}

std::optional<double> numberMember(const Context& ctx, const tinygltf::Value& obj, const char* key,
                                   const std::string& path) {
    if (!obj.Has(key)) return std::nullopt;
    const tinygltf::Value& v = obj.Get(key);
    const std::string field = fmt::format("{}.{}", path, key);
    if (!v.IsNumber()) ctx.fail(field, "expected a number");
    return finiteNumber(ctx, v.GetNumberAsDouble(), field);
}

std::optional<glm::vec2> vec2Member(const Context& ctx, const tinygltf::Value& obj, const char* key,
                                    const std::string& path) {
    if (!obj.Has(key)) return std::nullopt;
    const tinygltf::Value& v = obj.Get(key);
    const std::string field = fmt::format("{}.{}", path, key);
    if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
        ctx.fail(field, "expected an array of 2 numbers");
    return glm::vec2(finiteNumber(ctx, v.Get(0).GetNumberAsDouble(), field),
                     finiteNumber(ctx, v.Get(1).GetNumberAsDouble(), field));
}

WrapMode wrapMode(int mode) {
    switch (mode) {
        case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
            return WrapMode::ClampToEdge;
        case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
            return WrapMode::MirroredRepeat;
        default:
            return WrapMode::Repeat;  // values were checked in pass 1
    }
}

TextureRef textureRef(Context& ctx, const Scene& scene, int index, int texCoord,
                      const tinygltf::ExtensionMap& extensions, const std::string& field) {
    TextureRef ref;
    if (index < 0) return ref;
    if (static_cast<std::size_t>(index) >= scene.textures.size())
        ctx.fail(field + ".index",
                 fmt::format("index {} out of range ({} textures)", index, scene.textures.size()));
    if (scene.textures[static_cast<std::size_t>(index)].image < 0) {
        ctx.warnOnce(fmt::format("nosource:{}", index),
                     fmt::format("{}: textures[{}] has no image source; ignored", field, index));
        return ref;
    }
    int set = texCoord;
    if (const tinygltf::Value* tt = findExtension(extensions, "KHR_texture_transform")) {
        const std::string path = field + ".extensions.KHR_texture_transform";
        if (!tt->IsObject()) ctx.fail(path, "expected an object");
        const glm::vec2 offset = vec2Member(ctx, *tt, "offset", path).value_or(glm::vec2(0.0f));
        const glm::vec2 scale = vec2Member(ctx, *tt, "scale", path).value_or(glm::vec2(1.0f));
        const float rotation =
            static_cast<float>(numberMember(ctx, *tt, "rotation", path).value_or(0.0));
        ref.uvTransform = textureTransformMatrix(offset, rotation, scale);
        if (tt->Has("texCoord")) {
            const tinygltf::Value& tc = tt->Get("texCoord");
            if (!tc.IsInt() || tc.GetNumberAsInt() < 0)
                ctx.fail(path + ".texCoord", "expected a non-negative integer");
            set = tc.GetNumberAsInt();
        }
    }
    if (set < 0 || set > 1) {
        ctx.warn(
            fmt::format("{} uses TEXCOORD_{}; only TEXCOORD_0 and TEXCOORD_1 are loaded, so "
                        "the texture is ignored",
                        field, set));
        return ref;
    }
    ref.texture = index;
    ref.texCoord = set;
    return ref;
}

// A factor of a material extension, in [0, 1] (rounding just outside is clamped); anything
// else is refused, since the extensions' schemas bound them.
std::optional<float> extensionUnitFactor(const Context& ctx, const tinygltf::Value& obj,
                                         const char* key, const std::string& path) {
    const std::optional<double> v = numberMember(ctx, obj, key, path);
    if (!v) return std::nullopt;
    return unitFactor(ctx, *v, fmt::format("{}.{}", path, key));
}

// An RGB colour of a material extension: three finite numbers, none negative, and at most 1
// where the schema says so (specularColorFactor may exceed 1; attenuationColor may not).
std::optional<glm::vec3> colorMember(const Context& ctx, const tinygltf::Value& obj,
                                     const char* key, const std::string& path, bool atMostOne) {
    if (!obj.Has(key)) return std::nullopt;
    const tinygltf::Value& c = obj.Get(key);
    const std::string field = fmt::format("{}.{}", path, key);
    if (!c.IsArray() || c.ArrayLen() != 3) ctx.fail(field, "expected an array of 3 numbers");
    glm::vec3 out;
    for (int k = 0; k < 3; ++k) {
        if (!c.Get(k).IsNumber()) ctx.fail(field, "expected an array of 3 numbers");
        const double v = finiteNumber(ctx, c.Get(k).GetNumberAsDouble(), field);
        if (v < 0.0) ctx.fail(field, fmt::format("{} is negative", v));
        if (atMostOne && v > 1.0 + 1e-4) ctx.fail(field, fmt::format("{} is above 1", v));
        out[k] = static_cast<float>(atMostOne ? std::min(v, 1.0) : v);
    }
    return out;
}

// A textureInfo inside a material extension: tinygltf leaves those as plain JSON values, so
// what it checks for the core textureInfos is checked here.
TextureRef extensionTextureRef(Context& ctx, const Scene& scene, const tinygltf::Value& ext,
                               const char* key, const std::string& path) {
    if (!ext.Has(key)) return {};
    const tinygltf::Value& info = ext.Get(key);
    const std::string field = fmt::format("{}.{}", path, key);
    if (!info.IsObject()) ctx.fail(field, "expected an object");
    const auto nonNegativeInt = [&](const char* member) {
        const tinygltf::Value& v = info.Get(member);
        if (!v.IsInt() || v.GetNumberAsInt() < 0)
            ctx.fail(fmt::format("{}.{}", field, member), "expected a non-negative integer");
        return v.GetNumberAsInt();
    };
    if (!info.Has("index")) ctx.fail(field + ".index", "missing (required)");
    const int index = nonNegativeInt("index");
    const int texCoord = info.Has("texCoord") ? nonNegativeInt("texCoord") : 0;
    tinygltf::ExtensionMap extensions;
    if (info.Has("extensions")) {
        const tinygltf::Value& e = info.Get("extensions");
        if (!e.IsObject()) ctx.fail(field + ".extensions", "expected an object");
        for (const std::string& name : e.Keys())
            extensions[name] = e.Get(name);
    }
    // Noise on the slots it may drive is bound after the materials (gltf_noise_extension.cpp);
    // this texture stays its fallback.
    const bool noiseSlot = std::any_of(
        std::begin(noisejson::kSlots), std::end(noisejson::kSlots), [&](noisejson::Slot slot) {
            const std::string_view extension = noisejson::slotExtension(slot);
            return noisejson::slotKey(slot) == key && !extension.empty() &&
                   path.ends_with(extension);
        });
    if (extensions.count("GABORTRACE_gabor_noise") && !noiseSlot)
        ctx.fail(field + ".extensions.GABORTRACE_gabor_noise",
                 "Gabor noise can stand in only for " + noisejson::slotList());
    TextureRef ref = textureRef(ctx, scene, index, texCoord, extensions, field);
    ref.scale = static_cast<float>(numberMember(ctx, info, "scale", field).value_or(1.0));
    return ref;
}

// The extension object `name` of a material, checked to be an object, or null.
const tinygltf::Value* materialExtension(const Context& ctx, const tinygltf::Material& m,
                                         const char* name, const std::string& path) {
    const tinygltf::Value* ext = findExtension(m.extensions, name);
    if (ext && !ext->IsObject()) ctx.fail(path, "expected an object");
    return ext;
}

void loadLayerExtensions(Context& ctx, const Scene& scene, const tinygltf::Material& m,
                         const std::string& field, Material& out) {
    const std::string iorPath = field + ".extensions.KHR_materials_ior";
    if (const tinygltf::Value* e = materialExtension(ctx, m, "KHR_materials_ior", iorPath)) {
        const double ior = numberMember(ctx, *e, "ior", iorPath).value_or(1.5);
        // The schema allows 0 besides [1, inf): the formula's limit of an infinite index.
        if (ior != 0.0 && ior < 1.0)
            ctx.fail(iorPath + ".ior", fmt::format("{} is below 1 (and not 0)", ior));
        out.ior = static_cast<float>(ior);
    }
    const std::string specPath = field + ".extensions.KHR_materials_specular";
    if (const tinygltf::Value* e = materialExtension(ctx, m, "KHR_materials_specular", specPath)) {
        out.specularFactor =
            extensionUnitFactor(ctx, *e, "specularFactor", specPath).value_or(1.0f);
        out.specularTexture = extensionTextureRef(ctx, scene, *e, "specularTexture", specPath);
        // Above 1 is allowed (f0 is clamped after the ior's factor), negative is not.
        out.specularColorFactor =
            colorMember(ctx, *e, "specularColorFactor", specPath, /*atMostOne=*/false)
                .value_or(glm::vec3(1.0f));
        out.specularColorTexture =
            extensionTextureRef(ctx, scene, *e, "specularColorTexture", specPath);
    }
    const std::string coatPath = field + ".extensions.KHR_materials_clearcoat";
    if (const tinygltf::Value* e = materialExtension(ctx, m, "KHR_materials_clearcoat", coatPath)) {
        out.clearcoatFactor =
            extensionUnitFactor(ctx, *e, "clearcoatFactor", coatPath).value_or(0.0f);
        out.clearcoatTexture = extensionTextureRef(ctx, scene, *e, "clearcoatTexture", coatPath);
        out.clearcoatRoughnessFactor =
            extensionUnitFactor(ctx, *e, "clearcoatRoughnessFactor", coatPath).value_or(0.0f);
        out.clearcoatRoughnessTexture =
            extensionTextureRef(ctx, scene, *e, "clearcoatRoughnessTexture", coatPath);
        out.clearcoatNormalTexture =
            extensionTextureRef(ctx, scene, *e, "clearcoatNormalTexture", coatPath);
    }
    const std::string transPath = field + ".extensions.KHR_materials_transmission";
    if (const tinygltf::Value* e =
            materialExtension(ctx, m, "KHR_materials_transmission", transPath)) {
        out.transmissionFactor =
            extensionUnitFactor(ctx, *e, "transmissionFactor", transPath).value_or(0.0f);
        out.transmissionTexture =
            extensionTextureRef(ctx, scene, *e, "transmissionTexture", transPath);
    }
    const std::string volPath = field + ".extensions.KHR_materials_volume";
    if (const tinygltf::Value* e = materialExtension(ctx, m, "KHR_materials_volume", volPath)) {
        const double thickness = numberMember(ctx, *e, "thicknessFactor", volPath).value_or(0.0);
        if (thickness < 0.0)
            ctx.fail(volPath + ".thicknessFactor", fmt::format("{} is negative", thickness));
        out.thicknessFactor = static_cast<float>(thickness);
        out.thicknessTexture = extensionTextureRef(ctx, scene, *e, "thicknessTexture", volPath);
        if (const std::optional<double> d = numberMember(ctx, *e, "attenuationDistance", volPath)) {
            if (!(*d > 0.0))
                ctx.fail(volPath + ".attenuationDistance", fmt::format("{} is not above 0", *d));
            out.attenuationDistance = static_cast<float>(*d);
        }
        out.attenuationColor = colorMember(ctx, *e, "attenuationColor", volPath, /*atMostOne=*/true)
                                   .value_or(glm::vec3(1.0f));
    }
    const std::string sheenPath = field + ".extensions.KHR_materials_sheen";
    if (const tinygltf::Value* e = materialExtension(ctx, m, "KHR_materials_sheen", sheenPath)) {
        out.sheenColorFactor =
            colorMember(ctx, *e, "sheenColorFactor", sheenPath, /*atMostOne=*/true)
                .value_or(glm::vec3(0.0f));
        out.sheenColorTexture = extensionTextureRef(ctx, scene, *e, "sheenColorTexture", sheenPath);
        out.sheenRoughnessFactor =
            extensionUnitFactor(ctx, *e, "sheenRoughnessFactor", sheenPath).value_or(0.0f);
        out.sheenRoughnessTexture =
            extensionTextureRef(ctx, scene, *e, "sheenRoughnessTexture", sheenPath);
    }
    const std::string anisoPath = field + ".extensions.KHR_materials_anisotropy";
    if (const tinygltf::Value* e =
            materialExtension(ctx, m, "KHR_materials_anisotropy", anisoPath)) {
        out.anisotropyStrength =
            extensionUnitFactor(ctx, *e, "anisotropyStrength", anisoPath).value_or(0.0f);
        out.anisotropyRotation = static_cast<float>(
            numberMember(ctx, *e, "anisotropyRotation", anisoPath).value_or(0.0));
        out.anisotropyTexture = extensionTextureRef(ctx, scene, *e, "anisotropyTexture", anisoPath);
    }
    const std::string iridPath = field + ".extensions.KHR_materials_iridescence";
    if (const tinygltf::Value* e =
            materialExtension(ctx, m, "KHR_materials_iridescence", iridPath)) {
        out.iridescenceFactor =
            extensionUnitFactor(ctx, *e, "iridescenceFactor", iridPath).value_or(0.0f);
        out.iridescenceTexture =
            extensionTextureRef(ctx, scene, *e, "iridescenceTexture", iridPath);
        const double ior = numberMember(ctx, *e, "iridescenceIor", iridPath).value_or(1.3);
        if (ior < 1.0) ctx.fail(iridPath + ".iridescenceIor", fmt::format("{} is below 1", ior));
        out.iridescenceIor = static_cast<float>(ior);
        // The minimum may exceed the maximum (the texture then runs from thick to thin).
        const auto thickness = [&](const char* key, double fallback) {
            const double v = numberMember(ctx, *e, key, iridPath).value_or(fallback);
            if (v < 0.0)
                ctx.fail(fmt::format("{}.{}", iridPath, key), fmt::format("{} is negative", v));
            return static_cast<float>(v);
        };
        out.iridescenceThicknessMinimum = thickness("iridescenceThicknessMinimum", 100.0);
        out.iridescenceThicknessMaximum = thickness("iridescenceThicknessMaximum", 400.0);
        out.iridescenceThicknessTexture =
            extensionTextureRef(ctx, scene, *e, "iridescenceThicknessTexture", iridPath);
    }
    out.unlit = materialExtension(ctx, m, "KHR_materials_unlit",
                                  field + ".extensions.KHR_materials_unlit") != nullptr;
}

bool isUndecodedImage(const tinygltf::Image& image) {
    return (image.mimeType == "image/ktx2" || image.mimeType == "image/webp") && image.width == 0;
}

// tinygltf's image callback, wrapping its stb_image decoder so a failure names the image.
bool decodeImage(tinygltf::Image* image, const int index, std::string* err, std::string* warn,
                 int width, int height, const unsigned char* bytes, int size, void* user) {
    const auto& limits = *static_cast<const GltfLoadOptions*>(user);
    // KTX2 (KHR_texture_basisu) and WebP (EXT_texture_webp) have no decoder here: such an
    // image is left empty, and a texture that has only it is ignored (loadTextures); one with
    // a PNG or JPEG fallback source uses that.
    static constexpr unsigned char kKtx2Magic[12] = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32,
                                                     0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
    const bool ktx2 = size >= 12 && std::equal(kKtx2Magic, kKtx2Magic + 12, bytes);
    const bool webp =
        size >= 12 && std::memcmp(bytes, "RIFF", 4) == 0 && std::memcmp(bytes + 8, "WEBP", 4) == 0;
    if (ktx2 || webp) {
        image->mimeType = ktx2 ? "image/ktx2" : "image/webp";
        image->image.clear();
        image->width = image->height = image->component = image->bits = 0;
        return true;
    }
    int w = 0, h = 0, channels = 0;
    if (stbi_info_from_memory(bytes, size, &w, &h, &channels)) {
        const std::uint64_t bytesPerChannel = stbi_is_16_bit_from_memory(bytes, size) ? 2 : 1;
        const std::uint64_t decoded = std::uint64_t(w) * std::uint64_t(h) * 4 * bytesPerChannel;
        if (w > limits.maxImageSide || h > limits.maxImageSide || decoded > limits.maxImageBytes) {
            if (err)
                *err += fmt::format(
                    "images[{}]: {}x{} pixels would decode to {:.0f} MiB, beyond the limit of "
                    "{} pixels a side and {} MiB (--max-image-side, --max-image-mib)\n",
                    index, w, h, static_cast<double>(decoded) / (1 << 20), limits.maxImageSide,
                    limits.maxImageBytes >> 20);
            return false;
        }
    }
    std::string inner;
    if (tinygltf::LoadImageData(image, index, &inner, warn, width, height, bytes, size, nullptr))
        return true;
    if (err)
        *err += fmt::format(
            "images[{}]: cannot decode {}{} bytes (stb_image reads PNG and "
            "JPEG)\n",
            index, image->uri.empty() ? "its " : "'" + image->uri + "': ", size);
    return false;
}

}  // namespace

tinygltf::LoadImageDataFunction imageDecoder() {
    return &decodeImage;
}

}  // namespace gabortrace::gltf

namespace gabortrace {

glm::mat3 textureTransformMatrix(glm::vec2 offset, float rotation, glm::vec2 scale) {
    // The extension's T * R * S with R = [cos sin; -sin cos] (row-major, as its spec writes
    // it); glm is column-major, so each line below is one column.
    const float c = std::cos(rotation), s = std::sin(rotation);
    return glm::mat3(glm::vec3(c * scale.x, -s * scale.x, 0.0f),
                     glm::vec3(s * scale.y, c * scale.y, 0.0f),
                     glm::vec3(offset.x, offset.y, 1.0f));
}

}  // namespace gabortrace

namespace gabortrace::gltf {

void loadImages(Context& ctx, tinygltf::Model& model, Scene& scene) {
    scene.images.reserve(model.images.size());
    for (std::size_t i = 0; i < model.images.size(); ++i) {
        tinygltf::Image& im = model.images[i];
        const std::string field = fmt::format("images[{}]", i);
        const bool external = !im.uri.empty() && !isDataUri(im.uri);
        if (isUndecodedImage(im)) {
            // A stand-in keeps the glTF indices; no texture refers to it (loadTextures).
            Image placeholder;
            placeholder.name = (external ? im.uri : fmt::format("image[{}]", i)) + " (not decoded)";
            placeholder.width = placeholder.height = 1;
            placeholder.channels = 4;
            placeholder.data = {255, 255, 255, 255};
            scene.images.push_back(std::move(placeholder));
            continue;
        }
        if (im.image.empty()) {
            if (external)
                ctx.fail(field + ".uri", fmt::format("could not read '{}' ({})", im.uri,
                                                     resolveUri(ctx, im.uri).string()));
            ctx.fail(field, "has no decoded image data");
        }
        if (im.width < 1 || im.height < 1 || im.component < 1 || im.component > 4 ||
            (im.bits != 8 && im.bits != 16))
            ctx.fail(field, fmt::format("decoded to an unusable {}x{}x{} image of {} bits",
                                        im.width, im.height, im.component, im.bits));
        const std::size_t expected =
            static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) *
            static_cast<std::size_t>(im.component) * static_cast<std::size_t>(im.bits / 8);
        if (im.image.size() != expected)
            ctx.fail(field,
                     fmt::format("decoded {} bytes, expected {}", im.image.size(), expected));
        Image out;
        out.name = !im.name.empty() ? im.name : external ? im.uri : fmt::format("image[{}]", i);
        out.width = im.width;
        out.height = im.height;
        out.channels = im.component;
        out.bitsPerChannel = im.bits;
        out.data = std::move(im.image);
        scene.images.push_back(std::move(out));
    }
}

void loadTextures(Context& ctx, const tinygltf::Model& model, Scene& scene) {
    scene.textures.reserve(model.textures.size());
    for (std::size_t i = 0; i < model.textures.size(); ++i) {
        const tinygltf::Texture& tex = model.textures[i];
        Texture out;
        if (tex.source >= 0 && static_cast<std::size_t>(tex.source) >= scene.images.size())
            ctx.fail(
                fmt::format("textures[{}].source", i),
                fmt::format("index {} out of range ({} images)", tex.source, scene.images.size()));
        out.image = tex.source;
        // A KTX2 or WebP image (KHR_texture_basisu, EXT_texture_webp) cannot be decoded: the
        // texture has nothing to show unless its `source` is a PNG or JPEG fallback.
        const bool undecodable =
            tex.source >= 0 && isUndecodedImage(model.images[static_cast<std::size_t>(tex.source)]);
        if (tex.source < 0 || undecodable)
            for (const char* ext : {"KHR_texture_basisu", "EXT_texture_webp"})
                if (tex.extensions.count(ext))
                    ctx.warnOnce(
                        fmt::format("undecodable:{}", i),
                        fmt::format(
                            "textures[{}] has only a {} image ({}), which "
                            "gabortrace cannot decode, and no PNG or JPEG "
                            "fallback source; it is ignored",
                            i, std::string_view(ext) == "EXT_texture_webp" ? "WebP" : "KTX2", ext));
        if (undecodable) out.image = -1;
        if (tex.sampler >= 0) {
            if (static_cast<std::size_t>(tex.sampler) >= model.samplers.size())
                ctx.fail(fmt::format("textures[{}].sampler", i),
                         fmt::format("index {} out of range ({} samplers)", tex.sampler,
                                     model.samplers.size()));
            const tinygltf::Sampler& s = model.samplers[static_cast<std::size_t>(tex.sampler)];
            out.sampler.wrapS = wrapMode(s.wrapS);
            out.sampler.wrapT = wrapMode(s.wrapT);
            out.sampler.nearestMag = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
        }
        scene.textures.push_back(out);
    }
}

void loadMaterials(Context& ctx, const tinygltf::Model& model, Scene& scene) {
    scene.materials.reserve(model.materials.size());
    for (std::size_t i = 0; i < model.materials.size(); ++i) {
        const tinygltf::Material& m = model.materials[i];
        const std::string field = fmt::format("materials[{}]", i);
        const std::string pbrField = field + ".pbrMetallicRoughness";
        const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
        Material out;
        out.name = m.name.empty() ? field : m.name;

        if (pbr.baseColorFactor.size() != 4)
            ctx.fail(pbrField + ".baseColorFactor",
                     fmt::format("has {} elements, expected 4", pbr.baseColorFactor.size()));
        for (int k = 0; k < 4; ++k)
            out.baseColorFactor[k] = unitFactor(ctx, pbr.baseColorFactor[static_cast<size_t>(k)],
                                                pbrField + ".baseColorFactor");
        out.metallicFactor = unitFactor(ctx, pbr.metallicFactor, pbrField + ".metallicFactor");
        out.roughnessFactor = unitFactor(ctx, pbr.roughnessFactor, pbrField + ".roughnessFactor");
        if (m.emissiveFactor.size() != 3)
            ctx.fail(field + ".emissiveFactor",
                     fmt::format("has {} elements, expected 3", m.emissiveFactor.size()));
        for (int k = 0; k < 3; ++k)
            out.emissiveFactor[k] = unitFactor(ctx, m.emissiveFactor[static_cast<size_t>(k)],
                                               field + ".emissiveFactor");
        if (const tinygltf::Value* es =
                findExtension(m.extensions, "KHR_materials_emissive_strength")) {
            const std::string path = field + ".extensions.KHR_materials_emissive_strength";
            if (!es->IsObject()) ctx.fail(path, "expected an object");
            const double strength = numberMember(ctx, *es, "emissiveStrength", path).value_or(1.0);
            if (strength < 0.0) ctx.fail(path + ".emissiveStrength", "is negative");
            out.emissiveStrength = static_cast<float>(strength);
        }

        out.baseColorTexture =
            textureRef(ctx, scene, pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                       pbr.baseColorTexture.extensions, pbrField + ".baseColorTexture");
        out.metallicRoughnessTexture = textureRef(
            ctx, scene, pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
            pbr.metallicRoughnessTexture.extensions, pbrField + ".metallicRoughnessTexture");
        out.normalTexture = textureRef(ctx, scene, m.normalTexture.index, m.normalTexture.texCoord,
                                       m.normalTexture.extensions, field + ".normalTexture");
        out.normalTexture.scale = static_cast<float>(
            finiteNumber(ctx, m.normalTexture.scale, field + ".normalTexture.scale"));
        out.occlusionTexture =
            textureRef(ctx, scene, m.occlusionTexture.index, m.occlusionTexture.texCoord,
                       m.occlusionTexture.extensions, field + ".occlusionTexture");
        out.occlusionTexture.scale =
            unitFactor(ctx, m.occlusionTexture.strength, field + ".occlusionTexture.strength");
        out.emissiveTexture =
            textureRef(ctx, scene, m.emissiveTexture.index, m.emissiveTexture.texCoord,
                       m.emissiveTexture.extensions, field + ".emissiveTexture");
        loadLayerExtensions(ctx, scene, m, field, out);

        if (m.alphaMode == "MASK")
            out.alphaMode = AlphaMode::Mask;
        else if (m.alphaMode == "BLEND")
            out.alphaMode = AlphaMode::Blend;
        else if (m.alphaMode == "OPAQUE")
            out.alphaMode = AlphaMode::Opaque;
        else
            ctx.fail(field + ".alphaMode",
                     fmt::format("'{}' is not OPAQUE, MASK or BLEND", m.alphaMode));
        const double cutoff = finiteNumber(ctx, m.alphaCutoff, field + ".alphaCutoff");
        if (cutoff < 0.0) ctx.fail(field + ".alphaCutoff", "is negative");
        out.alphaCutoff = static_cast<float>(cutoff);
        out.doubleSided = m.doubleSided;
        scene.materials.push_back(std::move(out));
    }
}

}  // namespace gabortrace::gltf
