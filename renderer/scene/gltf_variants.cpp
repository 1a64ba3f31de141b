// KHR_materials_variants: the file names its variants once (extensions.KHR_materials_variants
// .variants) and each primitive maps some of them to another material. Choosing a variant only
// changes which material index a primitive uses; the materials themselves are untouched.
#include <fmt/format.h>

#include "gltf_internal.h"

namespace gabortrace::gltf {
namespace {

constexpr const char* kExtension = "KHR_materials_variants";

const tinygltf::Value* extensionOf(const tinygltf::ExtensionMap& map) {
    const auto it = map.find(kExtension);
    return it == map.end() ? nullptr : &it->second;
}

int intValue(const Context& ctx, const tinygltf::Value& v, const std::string& field) {
    if (!v.IsInt() && !v.IsNumber()) ctx.fail(field, "expected a non-negative integer");
    const double d = v.GetNumberAsDouble();
    if (!(d >= 0.0 && d < 2147483648.0) || d != static_cast<double>(static_cast<int>(d)))
        ctx.fail(field, "expected a non-negative integer");
    return static_cast<int>(d);
}

}  // namespace

std::vector<std::string> materialVariants(const Context& ctx, const tinygltf::Model& model) {
    std::vector<std::string> names;
    const tinygltf::Value* ext = extensionOf(model.extensions);
    if (!ext) return names;
    const std::string field = fmt::format("extensions.{}.variants", kExtension);
    if (!ext->IsObject() || !ext->Get("variants").IsArray()) ctx.fail(field, "expected an array");
    const tinygltf::Value& variants = ext->Get("variants");
    for (std::size_t i = 0; i < variants.ArrayLen(); ++i) {
        const tinygltf::Value& v = variants.Get(static_cast<int>(i));
        if (!v.IsObject() || !v.Get("name").IsString())
            ctx.fail(fmt::format("{}[{}].name", field, i), "expected a string");
        names.push_back(v.Get("name").Get<std::string>());
    }
    return names;
}

std::function<int(int, int)> variantMaterials(const Context& ctx, const tinygltf::Model& model,
                                              const std::string& variant) {
    const auto defaults = [&model](int m, int p) {
        return model.meshes[static_cast<std::size_t>(m)]
            .primitives[static_cast<std::size_t>(p)]
            .material;
    };
    const std::vector<std::string> names = materialVariants(ctx, model);
    if (variant.empty()) return defaults;
    int chosen = -1;
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == variant) chosen = static_cast<int>(i);
    if (chosen < 0) {
        std::string list;
        for (const auto& n : names)
            list += (list.empty() ? "'" : ", '") + n + "'";
        ctx.fail(fmt::format("extensions.{}", kExtension),
                 names.empty()
                     ? fmt::format("no variant '{}': the file defines no variants", variant)
                     : fmt::format("no variant '{}' (the file has {})", variant, list));
    }
    // The material of every primitive under the chosen variant, checked once.
    std::vector<std::vector<int>> materials(model.meshes.size());
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        const auto& prims = model.meshes[m].primitives;
        for (std::size_t p = 0; p < prims.size(); ++p) {
            int material = prims[p].material;
            if (const tinygltf::Value* ext = extensionOf(prims[p].extensions)) {
                const std::string field =
                    fmt::format("meshes[{}].primitives[{}].extensions.{}", m, p, kExtension);
                const tinygltf::Value& mappings = ext->Get("mappings");
                if (!ext->IsObject() || !mappings.IsArray())
                    ctx.fail(field + ".mappings", "expected an array");
                for (std::size_t k = 0; k < mappings.ArrayLen(); ++k) {
                    const tinygltf::Value& mapping = mappings.Get(static_cast<int>(k));
                    const std::string mf = fmt::format("{}.mappings[{}]", field, k);
                    if (!mapping.IsObject() || !mapping.Get("variants").IsArray())
                        ctx.fail(mf + ".variants", "expected an array");
                    const tinygltf::Value& list = mapping.Get("variants");
                    bool applies = false;
                    for (std::size_t j = 0; j < list.ArrayLen(); ++j) {
                        const int v = intValue(ctx, list.Get(static_cast<int>(j)),
                                               fmt::format("{}.variants[{}]", mf, j));
                        if (static_cast<std::size_t>(v) >= names.size())
                            ctx.fail(fmt::format("{}.variants[{}]", mf, j),
                                     fmt::format("index {} out of range ({} variants)", v,
                                                 names.size()));
                        applies = applies || v == chosen;
                    }
                    if (applies)
                        material = intValue(ctx, mapping.Get("material"), mf + ".material");
                }
            }
            materials[m].push_back(material);
        }
    }
    return [materials = std::move(materials)](int m, int p) {
        return materials[static_cast<std::size_t>(m)][static_cast<std::size_t>(p)];
    };
}

}  // namespace gabortrace::gltf
