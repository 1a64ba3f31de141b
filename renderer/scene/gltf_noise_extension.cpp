// GABORTRACE_gabor_noise (docs/gltf-extension.md): Gabor noise definitions in the document's
// top-level extensions, referenced from the baseColorTexture, metallicRoughnessTexture and
// normalTexture textureInfos (their ordinary texture being the fallback for other viewers) or,
// where there is no fallback texture, from the material's own extensions object.
#include "gltf_noise_extension.h"

#include <algorithm>
#include <string>

#include <fmt/format.h>

namespace gabortrace::gltf {
namespace {

using Json = nlohmann::json;
using noisejson::element;
using noisejson::kExtensionName;
using noisejson::member;
using noisejson::Slot;

const Json* find(const Json& object, std::string_view key) {
    if (!object.is_object()) return nullptr;
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

const std::string kNoisesPath = fmt::format("extensions.{}.noises", kExtensionName);

// The extension object inside `owner`'s "extensions", if any.
const Json* extensionOf(const noisejson::Reader& r, const Json& owner, const std::string& path) {
    const Json* ext = find(owner, "extensions");
    if (!ext) return nullptr;
    if (!ext->is_object())
        r.fail(member(path, "extensions"), "expected an object, got " + noisejson::describe(*ext));
    return find(*ext, kExtensionName);
}

bool listedInUsed(const Json& doc) {
    const Json* used = find(doc, "extensionsUsed");
    return used && used->is_array() &&
           std::find(used->begin(), used->end(), Json(kExtensionName)) != used->end();
}

}  // namespace

NoiseExtension readNoiseExtension(Context& ctx, const nlohmann::json& doc) {
    const noisejson::Reader r(ctx.file());
    NoiseExtension out;
    bool seen = false;
    if (const Json* top = extensionOf(r, doc, "")) {
        seen = true;
        const std::string path = fmt::format("extensions.{}", kExtensionName);
        r.requireObject(*top, path);
        r.onlyKeys(*top, path, {"noises"});
        if (const Json* noises = find(*top, "noises"))
            out.noises = r.definitions(*noises, kNoisesPath);
    }

    const Json* materials = find(doc, "materials");
    for (std::size_t i = 0; materials && materials->is_array() && i < materials->size(); ++i) {
        const Json& m = (*materials)[i];
        const std::string mp = element("materials", i);
        // The normal slot's scale: the textureInfo's own normalTexture.scale there (the loader
        // reads it), the reference's "scale" on the material.
        const auto bind = [&](Slot slot, const Json& ref, const std::string& path,
                              bool onTextureInfo) {
            float scale = 1.0f;
            const int noise =
                slot == Slot::Normal && !onTextureInfo
                    ? r.normalReference(ref, path, out.noises.size(), kNoisesPath, scale)
                    : r.reference(ref, path, out.noises.size(), kNoisesPath);
            if (slot == Slot::Normal && onTextureInfo) {
                const Json* info = find(m, "normalTexture");
                const Json* s = info ? find(*info, "scale") : nullptr;
                if (s && s->is_number()) scale = static_cast<float>(s->get<double>());
            }
            const bool taken = std::any_of(
                out.bindings.begin(), out.bindings.end(),
                [&](const NoiseBinding& b) { return b.material == i && b.slot == slot; });
            if (taken)
                r.fail(path, fmt::format("{} already takes its noise from its textureInfo's "
                                         "extension; give one of the two",
                                         noisejson::slotKey(slot)));
            out.bindings.push_back({i, slot, noise, scale});
            seen = true;
        };

        // On the textureInfos: the ordinary texture there is the other viewers' fallback. The
        // normal slot's textureInfo sits on the material itself, those of material extensions
        // in the extension's object, the others under pbrMetallicRoughness.
        const Json* pbr = find(m, "pbrMetallicRoughness");
        const Json* materialExtensions = find(m, "extensions");
        for (Slot slot : noisejson::kSlots) {
            const std::string key(noisejson::slotKey(slot));
            const std::string_view extension = noisejson::slotExtension(slot);
            const bool onMaterial = slot == Slot::Normal;
            const Json* holder = onMaterial ? &m : pbr;
            std::string hp = onMaterial ? mp : member(mp, "pbrMetallicRoughness");
            if (!extension.empty()) {
                holder = materialExtensions && materialExtensions->is_object()
                             ? find(*materialExtensions, extension)
                             : nullptr;
                hp = member(member(mp, "extensions"), extension);
            }
            const Json* info = holder && holder->is_object() ? find(*holder, key) : nullptr;
            const std::string ip = member(hp, key);
            if (const Json* ref = info && info->is_object() ? extensionOf(r, *info, ip) : nullptr)
                bind(slot, *ref, member(member(ip, "extensions"), kExtensionName), true);
        }
        for (const char* key : {"occlusionTexture", "emissiveTexture"}) {
            const Json* info = find(m, key);
            const std::string ip = member(mp, key);
            if (info && extensionOf(r, *info, ip))
                r.fail(member(member(ip, "extensions"), kExtensionName),
                       "Gabor noise can stand in only for " + noisejson::slotList());
        }
        // On the material: noise with no fallback texture (glTF requires a textureInfo to
        // name a texture, so a slot without one is named here instead).
        if (const Json* ext = extensionOf(r, m, mp)) {
            const std::string ep = member(member(mp, "extensions"), kExtensionName);
            r.requireObject(*ext, ep);
            r.onlyKeys(
                *ext, ep,
                {noisejson::slotKey(Slot::BaseColor), noisejson::slotKey(Slot::MetallicRoughness),
                 noisejson::slotKey(Slot::Normal), noisejson::slotKey(Slot::Transmission),
                 noisejson::slotKey(Slot::SheenColor),
                 noisejson::slotKey(Slot::ClearcoatRoughness)});
            for (Slot slot : noisejson::kSlots)
                if (const Json* ref = find(*ext, noisejson::slotKey(slot)))
                    bind(slot, *ref, member(ep, noisejson::slotKey(slot)), false);
        }
    }
    if (seen && !listedInUsed(doc))
        ctx.warnOnce("noise-unlisted",
                     fmt::format("uses {} without listing it in extensionsUsed", kExtensionName));
    return out;
}

void applyNoiseExtension(Context& ctx, NoiseExtension extension, Scene& scene) {
    const noisejson::Reader r(ctx.file());
    for (const NoiseBinding& b : extension.bindings) {
        if (b.material >= scene.materials.size())
            ctx.fail(element("materials", b.material), "was not loaded");  // cannot happen
        const NoiseTexture& noise = extension.noises[static_cast<std::size_t>(b.noise)];
        const std::string noiseField = element(kNoisesPath, static_cast<std::size_t>(b.noise));
        noisejson::requireSlotOutput(scene, r, b.material, b.slot, noise, noiseField);
        noisejson::requireMeshInputs(scene, r, b.material, b.slot, noise, noiseField);
    }
    const int offset = static_cast<int>(scene.noises.size());
    for (NoiseTexture& n : extension.noises)
        scene.noises.push_back(std::move(n));
    for (const NoiseBinding& b : extension.bindings)
        noisejson::bindNoise(scene, b.material, b.slot, offset + b.noise, b.scale);
}

}  // namespace gabortrace::gltf
