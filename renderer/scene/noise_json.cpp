#include "noise_json.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "scene/gltf_loader.h"

namespace gabortrace::noisejson {
namespace {

using Json = nlohmann::json;

const Json* find(const Json& object, std::string_view key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

std::string joinKeys(std::initializer_list<std::string_view> keys) {
    std::string out;
    for (std::string_view k : keys)
        out += (out.empty() ? "" : ", ") + std::string(k);
    return out;
}

// Reads the members of one definition object, naming each field by its full path.
class DefinitionParser {
public:
    DefinitionParser(const Reader& reader, const Json& object, const std::string& path)
        : r_(reader), o_(object), path_(path) {}

    NoiseDefinition parse() {
        r_.requireObject(o_, path_);
        r_.onlyKeys(o_, path_, {"name",        "type",        "K",       "a",         "F0",
                                "w0",          "F0Range",     "w0Range", "impulses",  "seed",
                                "seeding",     "window",      "space",   "texCoord",  "uvScale",
                                "uvTransform", "coordinates", "scale",   "direction", "output"});
        NoiseDefinition d;
        gabor::GaborParams& p = d.params;
        if (const Json* v = find(o_, "name")) {
            if (!v->is_string()) r_.fail(field("name"), "expected a string, got " + describe(*v));
            d.name = v->get<std::string>();
        }
        p.type = type();
        usedOnlyBy("F0", {gabor::NoiseType::Anisotropic, gabor::NoiseType::Isotropic});
        usedOnlyBy("w0", {gabor::NoiseType::Anisotropic});
        usedOnlyBy("F0Range", {gabor::NoiseType::BandLimited});
        usedOnlyBy("w0Range", {gabor::NoiseType::BandLimited});
        p.K = number("K").value_or(p.K);
        p.a = number("a").value_or(p.a);
        p.F0 = number("F0").value_or(p.F0);
        p.w0 = number("w0").value_or(p.w0);
        if (const auto range = pair("F0Range")) std::tie(p.F0Min, p.F0Max) = *range;
        if (const auto range = pair("w0Range")) std::tie(p.w0Min, p.w0Max) = *range;
        p.impulsesPerKernel = static_cast<int>(
            integer("impulses", 1, gabor::kMaxImpulsesPerKernel).value_or(p.impulsesPerKernel));
        p.seed = static_cast<std::uint32_t>(integer("seed", 0, UINT32_MAX).value_or(p.seed));
        if (const Json* v = find(o_, "seeding")) {
            const std::string s = string(*v, "seeding");
            const auto seeding = gabor::parseSeeding(s);
            if (!seeding || gabor::toString(*seeding) != s)
                r_.fail(field("seeding"), fmt::format("'{}' is not mixed or paper", s));
            p.seeding = *seeding;
        }
        if (const Json* v = find(o_, "window")) {
            const std::string s = string(*v, "window");
            const auto window = gabor::parseWindow(s);
            if (!window)
                r_.fail(field("window"), fmt::format("'{}' is not truncated or smooth", s));
            p.window = *window;
        }
        d.space = space();
        if (isVolumetric(d.space)) {
            usedOnlyInUv("texCoord");
            usedOnlyInUv("uvScale");
            usedOnlyInUv("uvTransform");
            if (d.space != NoiseSpace::Surface && find(o_, "w0"))
                r_.fail(field("w0"),
                        fmt::format("not read in {} space (its anisotropic kernels all point "
                                    "along \"direction\")",
                                    toString(d.space)));
            d.coordinates = coordinates();
            if (const auto scale = number("scale")) {
                if (!std::isfinite(*scale) || !(*scale > 0.0))
                    r_.fail(field("scale"),
                            fmt::format("must be finite and > 0 (got {})", describe(o_["scale"])));
                d.scale = static_cast<float>(*scale);
            }
            direction(d);
        } else {
            for (const char* key : {"coordinates", "scale", "direction"})
                if (find(o_, key))
                    r_.fail(field(key),
                            "applies only to the surface, sliced and solid spaces (space is uv)");
            d.texCoord = static_cast<int>(integer("texCoord", 0, 1).value_or(0));
            d.uvToNoise = uvToNoise();
        }
        const Json* out = find(o_, "output");
        if (!out) r_.fail(field("output"), "missing (required)");
        d.output = output(*out, field("output"));

        // Everything above checked shapes and the ranges fields can be checked alone in; the
        // definition's own validation has the last word and names the field it rejects.
        if (const std::string m = validateNoiseDefinition(d); !m.empty()) {
            const auto colon = m.find(": ");
            if (colon == std::string::npos) r_.fail(path_, m);
            r_.fail(member(path_, m.substr(0, colon)), m.substr(colon + 2));
        }
        return d;
    }

private:
    std::string field(std::string_view key) const { return member(path_, key); }

    std::string string(const Json& v, std::string_view key) const {
        if (!v.is_string()) r_.fail(field(key), "expected a string, got " + describe(v));
        return v.get<std::string>();
    }

    gabor::NoiseType type() const {
        const Json* v = find(o_, "type");
        if (!v) r_.fail(field("type"), "missing (required: anisotropic, isotropic or bandlimited)");
        const std::string s = string(*v, "type");
        for (gabor::NoiseType t : {gabor::NoiseType::Anisotropic, gabor::NoiseType::Isotropic,
                                   gabor::NoiseType::BandLimited})
            if (gabor::toString(t) == s) return t;
        r_.fail(field("type"), fmt::format("'{}' is not anisotropic, isotropic or bandlimited", s));
    }

    NoiseSpace space() const {
        const Json* v = find(o_, "space");
        if (!v) return NoiseSpace::Uv;
        const std::string s = string(*v, "space");
        for (NoiseSpace sp :
             {NoiseSpace::Uv, NoiseSpace::Surface, NoiseSpace::Sliced, NoiseSpace::Solid})
            if (toString(sp) == s) return sp;
        r_.fail(field("space"), fmt::format("'{}' is not uv, surface, sliced or solid", s));
    }

    NoiseCoordinates coordinates() const {
        const Json* v = find(o_, "coordinates");
        if (!v) return NoiseCoordinates::Object;
        const std::string s = string(*v, "coordinates");
        for (NoiseCoordinates c : {NoiseCoordinates::Object, NoiseCoordinates::World})
            if (toString(c) == s) return c;
        r_.fail(field("coordinates"), fmt::format("'{}' is not object or world", s));
    }

    // Shapes only; whether this noise reads a direction at all is validateNoiseDefinition's.
    void direction(NoiseDefinition& d) const {
        const Json* v = find(o_, "direction");
        if (!v) return;
        const std::string path = field("direction");
        if (v->is_string()) {
            if (v->get<std::string>() != "tangent")
                r_.fail(path, fmt::format("'{}' is not \"tangent\" (or give a vector [x, y, z])",
                                          v->get<std::string>()));
            d.directionSource = NoiseDirection::Tangent;
            return;
        }
        const auto n = numbers(*v, path, 3, 3, "a vector [x, y, z] or \"tangent\"");
        for (std::size_t i = 0; i < 3; ++i)
            if (!std::isfinite(n[i]))
                r_.fail(element(path, i), fmt::format("must be finite (got {})", n[i]));
        if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0) r_.fail(path, "must not be zero");
        d.directionSource = NoiseDirection::Constant;
        d.direction = glm::vec3(n[0], n[1], n[2]);
        // A vector whose float length underflows ([1e-30, 0, 0]) or overflows ([1e300, 0, 0])
        // still names a direction: normalised (in double, after scaling by its largest
        // component). Others are kept as written.
        const float len = glm::length(d.direction);
        if (!std::isfinite(len) || !(len > 0.0f)) {
            const double m = std::max({std::abs(n[0]), std::abs(n[1]), std::abs(n[2])});
            const glm::dvec3 scaled(n[0] / m, n[1] / m, n[2] / m);
            d.direction = glm::vec3(scaled / std::sqrt(glm::dot(scaled, scaled)));
        }
    }

    void usedOnlyInUv(std::string_view key) const {
        if (find(o_, key))
            r_.fail(field(key), fmt::format("applies only to uv space (space is {})",
                                            o_["space"].get<std::string>()));
    }

    // A field the noise type does not read is refused rather than ignored: it says the writer
    // expected an effect that will not happen.
    void usedOnlyBy(std::string_view key, std::initializer_list<gabor::NoiseType> types) const {
        if (!find(o_, key)) return;
        const auto type = o_["type"].get<std::string>();
        for (gabor::NoiseType t : types)
            if (gabor::toString(t) == type) return;
        std::string names;
        for (gabor::NoiseType t : types)
            names += (names.empty() ? "" : " and ") + std::string(gabor::toString(t));
        r_.fail(field(key), fmt::format("applies only to {} noise (type is {})", names, type));
    }

    std::optional<double> number(std::string_view key) const {
        const Json* v = find(o_, key);
        if (!v) return std::nullopt;
        if (!v->is_number()) r_.fail(field(key), "expected a number, got " + describe(*v));
        return v->get<double>();
    }

    std::optional<std::int64_t> integer(std::string_view key, std::int64_t lo,
                                        std::int64_t hi) const {
        const Json* v = find(o_, key);
        if (!v) return std::nullopt;
        const std::string msg = fmt::format("must be an integer in [{}, {}]", lo, hi);
        if (!v->is_number_integer()) r_.fail(field(key), msg + ", got " + describe(*v));
        if (v->is_number_unsigned() ? v->get<std::uint64_t>() > static_cast<std::uint64_t>(hi)
                                    : (v->get<std::int64_t>() < lo || v->get<std::int64_t>() > hi))
            r_.fail(field(key), msg + ", got " + describe(*v));
        return v->get<std::int64_t>();
    }

    std::vector<double> numbers(const Json& v, const std::string& path, std::size_t minCount,
                                std::size_t maxCount, std::string_view what) const {
        if (!v.is_array() || v.size() < minCount || v.size() > maxCount)
            r_.fail(path, fmt::format("expected {}, got {}", what, describe(v)));
        std::vector<double> out;
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (!v[i].is_number())
                r_.fail(element(path, i), "expected a number, got " + describe(v[i]));
            out.push_back(v[i].get<double>());
        }
        return out;
    }

    std::optional<std::pair<double, double>> pair(std::string_view key) const {
        const Json* v = find(o_, key);
        if (!v) return std::nullopt;
        const auto n = numbers(*v, field(key), 2, 2, "an array [min, max]");
        return std::pair(n[0], n[1]);
    }

    glm::mat3 uvToNoise() const {
        glm::mat3 transform(1.0f);
        if (const Json* v = find(o_, "uvTransform")) {
            const std::string path = field("uvTransform");
            const auto n =
                numbers(*v, path, 4, 6, "4 numbers (a 2x2 matrix) or 6 (2x3 affine), column-major");
            if (n.size() == 5) r_.fail(path, "expected 4 or 6 numbers, got 5");
            for (std::size_t i = 0; i < n.size(); ++i)
                if (!std::isfinite(n[i]))
                    r_.fail(element(path, i), fmt::format("must be finite (got {})", n[i]));
            transform[0] = glm::vec3(n[0], n[1], 0.0);
            transform[1] = glm::vec3(n[2], n[3], 0.0);
            if (n.size() == 6) transform[2] = glm::vec3(n[4], n[5], 1.0);
            const double det = n[0] * n[3] - n[2] * n[1];
            if (!(std::abs(det) > 0.0))
                r_.fail(path, "is singular (its 2x2 part has determinant 0)");
        }
        glm::vec2 scale(1.0f);
        if (const Json* v = find(o_, "uvScale")) {
            const std::string path = field("uvScale");
            if (v->is_number()) {
                scale = glm::vec2(static_cast<float>(v->get<double>()));
                if (!std::isfinite(v->get<double>()) || v->get<double>() <= 0.0)
                    r_.fail(path, fmt::format("must be finite and > 0 (got {})", describe(*v)));
            } else {
                const auto n = numbers(*v, path, 2, 2, "a number or an array [su, sv]");
                for (std::size_t i = 0; i < 2; ++i)
                    if (!std::isfinite(n[i]) || n[i] <= 0.0)
                        r_.fail(element(path, i),
                                fmt::format("must be finite and > 0 (got {})", n[i]));
                scale = glm::vec2(static_cast<float>(n[0]), static_cast<float>(n[1]));
            }
        }
        glm::mat3 s(1.0f);
        s[0][0] = scale.x;
        s[1][1] = scale.y;
        return s * transform;
    }

    glm::vec3 color(const Json& v, const std::string& path) const {
        const auto n = numbers(v, path, 3, 3, "an RGB colour [r, g, b]");
        return glm::vec3(n[0], n[1], n[2]);
    }

    NoiseOutput output(const Json& v, const std::string& path) const {
        r_.requireObject(v, path);
        NoiseOutput out;
        std::vector<std::string> kinds;
        for (const auto& [key, value] : v.items()) {
            (void)value;
            if (key == "colors" || key == "ramp" || key == "range" || key == "height")
                kinds.push_back(key);
            else if (key != "extensions" && key != "extras")
                r_.fail(member(path, key),
                        "unknown output kind (expected one of colors, ramp, range, height)");
        }
        if (kinds.empty()) r_.fail(path, "needs one of colors, ramp, range or height");
        if (kinds.size() > 1)
            r_.fail(path, fmt::format("has both {} and {}; give one", kinds[0], kinds[1]));
        const std::string kind = kinds[0];
        const Json& value = v[kind];
        const std::string vp = member(path, kind);
        if (kind == "colors") {
            out.kind = NoiseOutput::Kind::Colors;
            if (!value.is_array() || value.size() != 2)
                r_.fail(vp,
                        "expected two RGB colours [[r, g, b], [r, g, b]], got " + describe(value));
            for (std::size_t k = 0; k < 2; ++k)
                out.colors[k] = color(value[k], element(vp, k));
        } else if (kind == "ramp") {
            out.kind = NoiseOutput::Kind::Ramp;
            if (!value.is_array() || value.size() < 2)
                r_.fail(vp, "expected at least two stops [[t, [r, g, b]], ...], got " +
                                describe(value));
            for (std::size_t i = 0; i < value.size(); ++i) {
                const Json& stop = value[i];
                const std::string sp = element(vp, i);
                if (!stop.is_array() || stop.size() != 2)
                    r_.fail(sp, "expected a stop [t, [r, g, b]], got " + describe(stop));
                if (!stop[0].is_number())
                    r_.fail(element(sp, 0), "expected a number, got " + describe(stop[0]));
                out.ramp.push_back(
                    {static_cast<float>(stop[0].get<double>()), color(stop[1], element(sp, 1))});
            }
        } else if (kind == "height") {
            out.kind = NoiseOutput::Kind::Height;
            if (!value.is_number())
                r_.fail(vp,
                        "expected a number (the relief's height in noise units per standard "
                        "deviation), got " +
                            describe(value));
            out.height = static_cast<float>(value.get<double>());
        } else {
            out.kind = NoiseOutput::Kind::Range;
            const auto n = numbers(value, vp, 2, 2, "an array [lo, hi]");
            out.range[0] = static_cast<float>(n[0]);
            out.range[1] = static_cast<float>(n[1]);
        }
        return out;
    }

    const Reader& r_;
    const Json& o_;
    const std::string& path_;
};

}  // namespace

namespace {

// dump() recurses once per level and writes everything: containers are written here at
// most three levels deep and only until the message has enough, so a value nested 100,000
// deep costs no more than a short one.
void describeInto(const nlohmann::json& value, int levels, std::string& out) {
    constexpr std::size_t kEnough = 41;
    if (!value.is_structured()) {
        out += value.dump();
        return;
    }
    const bool object = value.is_object();
    out += object ? '{' : '[';
    if (levels == 0) {
        if (!value.empty()) out += "...";
    } else {
        bool first = true;
        for (auto it = value.begin(); it != value.end() && out.size() < kEnough; ++it) {
            if (!first) out += ',';
            first = false;
            if (object) out += nlohmann::json(it.key()).dump() + ':';
            describeInto(*it, levels - 1, out);
        }
    }
    out += object ? '}' : ']';
}

}  // namespace

std::string describe(const nlohmann::json& value) {
    std::string s;
    describeInto(value, 3, s);
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return s;
}

std::string member(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
}

std::string element(const std::string& path, std::size_t index) {
    return fmt::format("{}[{}]", path, index);
}

std::string_view slotKey(Slot slot) {
    switch (slot) {
        case Slot::BaseColor:
            return "baseColorTexture";
        case Slot::MetallicRoughness:
            return "metallicRoughnessTexture";
        case Slot::Normal:
            return "normalTexture";
        case Slot::Transmission:
            return "transmissionTexture";
        case Slot::SheenColor:
            return "sheenColorTexture";
        case Slot::ClearcoatRoughness:
            return "clearcoatRoughnessTexture";
    }
    return "";
}

std::string_view slotExtension(Slot slot) {
    switch (slot) {
        case Slot::Transmission:
            return "KHR_materials_transmission";
        case Slot::SheenColor:
            return "KHR_materials_sheen";
        case Slot::ClearcoatRoughness:
            return "KHR_materials_clearcoat";
        default:
            return "";
    }
}

std::string slotList() {
    std::string out;
    const std::size_t n = std::size(kSlots);
    for (std::size_t i = 0; i < n; ++i) {
        if (i > 0) out += i + 1 == n ? " and " : ", ";
        out += slotKey(kSlots[i]);
    }
    return out;
}

TextureRef& slotRef(Material& material, Slot slot) {
    switch (slot) {
        case Slot::BaseColor:
            return material.baseColorTexture;
        case Slot::MetallicRoughness:
            return material.metallicRoughnessTexture;
        case Slot::Normal:
            return material.normalTexture;
        case Slot::Transmission:
            return material.transmissionTexture;
        case Slot::SheenColor:
            return material.sheenColorTexture;
        case Slot::ClearcoatRoughness:
            break;
    }
    return material.clearcoatRoughnessTexture;
}

void Reader::fail(std::string_view field, std::string_view problem) const {
    if (field.empty()) throw SceneError(fmt::format("{}: {}", file_, problem));
    throw SceneError(fmt::format("{}: {}: {}", file_, field, problem));
}

void Reader::requireObject(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_object()) fail(path, "expected an object, got " + describe(value));
}

void Reader::onlyKeys(const nlohmann::json& object, const std::string& path,
                      std::initializer_list<std::string_view> allowed) const {
    for (const auto& [key, value] : object.items()) {
        if (key == "extras") continue;
        if (key == "extensions") {
            if (!value.is_object())
                fail(member(path, key), "expected an object, got " + describe(value));
            continue;
        }
        if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
            fail(member(path, key), fmt::format("unknown field (expected {})", joinKeys(allowed)));
    }
}

NoiseTexture Reader::definition(const nlohmann::json& value, const std::string& path) const {
    NoiseDefinition d = DefinitionParser(*this, value, path).parse();
    try {
        return NoiseTexture(std::move(d));
    } catch (const std::invalid_argument& e) {
        fail(path, e.what());  // validated above; kept so no other exception type escapes
    }
}

std::vector<NoiseTexture> Reader::definitions(const nlohmann::json& value,
                                              const std::string& path) const {
    if (!value.is_array())
        fail(path, "expected an array of noise definitions, got " + describe(value));
    std::vector<NoiseTexture> out;
    out.reserve(value.size());
    for (std::size_t i = 0; i < value.size(); ++i)
        out.push_back(definition(value[i], element(path, i)));
    return out;
}

int Reader::normalReference(const nlohmann::json& value, const std::string& path,
                            std::size_t noiseCount, std::string_view arrayPath,
                            float& scale) const {
    requireObject(value, path);
    onlyKeys(value, path, {"noise", "scale"});
    scale = 1.0f;
    if (const Json* s = find(value, "scale")) {
        if (!s->is_number() || !std::isfinite(s->get<double>()) || std::abs(s->get<double>()) > 1e6)
            fail(member(path, "scale"),
                 "expected a finite number (normalTexture.scale, |scale| <= 1e6), got " +
                     describe(*s));
        scale = static_cast<float>(s->get<double>());
    }
    Json plain = Json::object();
    plain["noise"] = value.contains("noise") ? value["noise"] : Json();
    if (!value.contains("noise")) plain.erase("noise");
    return reference(plain, path, noiseCount, arrayPath);
}

int Reader::reference(const nlohmann::json& value, const std::string& path, std::size_t noiseCount,
                      std::string_view arrayPath) const {
    requireObject(value, path);
    onlyKeys(value, path, {"noise"});
    const Json* v = find(value, "noise");
    const std::string field = member(path, "noise");
    if (!v) fail(field, "missing (required: an index into " + std::string(arrayPath) + ")");
    if (!v->is_number_unsigned())
        fail(field, "expected a non-negative integer, got " + describe(*v));
    const std::uint64_t index = v->get<std::uint64_t>();
    if (index >= noiseCount)
        fail(field, fmt::format("index {} out of range ({} has {} entries)", index, arrayPath,
                                noiseCount));
    return static_cast<int>(index);
}

void bindNoise(Scene& scene, std::size_t material, Slot slot, int index, float scale) {
    TextureRef& ref = slotRef(scene.materials.at(material), slot);
    ref = TextureRef{};
    ref.noise = index;
    ref.texCoord = scene.noises.at(static_cast<std::size_t>(index)).definition().texCoord;
    if (slot == Slot::Normal) ref.scale = scale;
}

void requireSlotOutput(const Scene& scene, const Reader& reader, std::size_t material, Slot slot,
                       const NoiseTexture& noise, const std::string& noiseField) {
    const bool relief = noise.definition().output.kind == NoiseOutput::Kind::Height;
    if (relief == (slot == Slot::Normal)) return;
    const Material& m = scene.materials.at(material);
    const std::string where =
        fmt::format("on material '{}' (materials[{}].{})", m.name, material, slotKey(slot));
    if (relief)
        reader.fail(
            member(noiseField, "output"),
            fmt::format("{}: output height is relief, which only normalTexture takes", where));
    reader.fail(member(noiseField, "output"),
                fmt::format("{}: normalTexture takes relief only (output {{\"height\": h}}), not "
                            "{}",
                            where, toString(noise.definition().output.kind)));
}

void requireMeshInputs(const Scene& scene, const Reader& reader, std::size_t material, Slot slot,
                       const NoiseTexture& noise, const std::string& noiseField) {
    const NoiseDefinition& d = noise.definition();
    const bool readsUv = d.space == NoiseSpace::Uv;
    const bool readsTangent = d.directionSource == NoiseDirection::Tangent;
    if (!readsUv && !readsTangent) return;
    for (std::size_t k = 0; k < scene.meshes.size(); ++k) {
        const Mesh& mesh = scene.meshes[k];
        if (mesh.material < 0 || static_cast<std::size_t>(mesh.material) != material) continue;
        const bool lacksUv = readsUv && mesh.texcoords[d.texCoord & 1].empty();
        const bool lacksTangent = readsTangent && mesh.tangents.empty();
        if (!lacksUv && !lacksTangent) continue;
        const Material& m = scene.materials[material];
        const std::string noiseName = d.name.empty() ? "" : fmt::format(" '{}'", d.name);
        const std::string meshName =
            mesh.name.empty() ? fmt::format("meshes[{}]", k) : fmt::format("'{}'", mesh.name);
        const std::string where = fmt::format("noise{} on material '{}' (materials[{}].{})",
                                              noiseName, m.name, material, slotKey(slot));
        if (lacksUv)
            reader.fail(noiseField,
                        fmt::format("{} reads TEXCOORD_{}, which mesh {} does not have (give "
                                    "the mesh TEXCOORD_{}, or use \"space\": \"surface\" or "
                                    "\"sliced\", which need no uv)",
                                    where, d.texCoord, meshName, d.texCoord));
        reader.fail(noiseField, fmt::format("{} is oriented by \"tangent\", which mesh {} does "
                                            "not have (give the mesh TANGENT, or a constant "
                                            "direction [x, y, z])",
                                            where, meshName));
    }
}

}  // namespace gabortrace::noisejson
