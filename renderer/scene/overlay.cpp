#include "scene/overlay.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <system_error>

#include <fmt/format.h>

#include "noise_json.h"
#include "scene/gltf_loader.h"
#include "scene/json_text.h"

namespace gabortrace {
namespace {

using Json = nlohmann::json;
using noisejson::describe;
using noisejson::element;
using noisejson::member;

const Json* find(const Json& object, std::string_view key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

std::string readText(const noisejson::Reader& r, const std::filesystem::path& file) {
    std::error_code ec;
    const auto status = std::filesystem::status(file, ec);
    if (ec || !std::filesystem::exists(status)) r.fail("", "no such file");
    if (std::filesystem::is_directory(status)) r.fail("", "is a directory, not a JSON file");
    // A device or pipe (/dev/zero) may never end.
    if (!std::filesystem::is_regular_file(status)) r.fail("", "not a regular file");
    std::ifstream in(file, std::ios::binary);
    if (!in) r.fail("", "cannot be read");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) r.fail("", "cannot be read");
    if (text.empty()) r.fail("", "file is empty");
    return text;
}

float unitNumber(const noisejson::Reader& r, const Json& v, const std::string& path) {
    if (!v.is_number()) r.fail(path, "expected a number, got " + describe(v));
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < 0.0 || x > 1.0)
        r.fail(path, fmt::format("must be finite and in [0, 1] (got {})", describe(v)));
    return static_cast<float>(x);
}

// The materials an assignment selects, or a message saying why there are none.
std::vector<std::size_t> select(const Scene& scene, const NoiseOverlay::Assignment& a,
                                std::string* problem) {
    std::vector<std::size_t> out;
    const std::string sceneName = scene.source.empty() ? "the scene" : scene.source.string();
    if (const auto* index = std::get_if<std::size_t>(&a.material)) {
        if (*index < scene.materials.size())
            out.push_back(*index);
        else
            *problem = fmt::format("index {} out of range ({} has {} materials)", *index, sceneName,
                                   scene.materials.size());
        return out;
    }
    const std::string& name = std::get<std::string>(a.material);
    for (std::size_t i = 0; i < scene.materials.size(); ++i)
        if (scene.materials[i].name == name) out.push_back(i);
    if (out.empty()) {
        std::string names;
        for (std::size_t i = 0; i < scene.materials.size() && names.size() < 120; ++i)
            names += (i ? ", '" : "'") + scene.materials[i].name + "'";
        *problem =
            scene.materials.empty()
                ? fmt::format("no material named '{}' ({} has no materials)", name, sceneName)
                : fmt::format("no material named '{}' in {} (it has {}{})", name, sceneName, names,
                              names.size() >= 120 ? ", ..." : "");
    }
    return out;
}

}  // namespace

NoiseOverlay NoiseOverlay::load(const std::filesystem::path& file) {
    const noisejson::Reader r(file.string());
    return parse(readText(r, file), file);
}

NoiseOverlay NoiseOverlay::parse(const std::string& text, const std::filesystem::path& file) {
    const noisejson::Reader r(file.string());
    std::string problem;
    const auto parsed = jsontext::parse(text, problem);
    if (!parsed) r.fail("", problem);
    const Json& doc = *parsed;
    r.requireObject(doc, "");
    r.onlyKeys(doc, "", {"noises", "materials"});
    NoiseOverlay overlay;
    overlay.file_ = file;
    if (const Json* noises = find(doc, "noises"))
        overlay.noises_ = r.definitions(*noises, "noises");
    const Json* materials = find(doc, "materials");
    if (!materials) r.fail("materials", "missing (required: the materials to put noise on)");
    if (!materials->is_array())
        r.fail("materials", "expected an array, got " + describe(*materials));
    for (std::size_t i = 0; i < materials->size(); ++i) {
        const Json& m = (*materials)[i];
        const std::string p = element("materials", i);
        r.requireObject(m, p);
        r.onlyKeys(m, p,
                   {"material", "baseColorTexture", "metallicRoughnessTexture", "normalTexture",
                    "baseColorFactor", "metallicFactor", "roughnessFactor"});
        Assignment a;
        a.field = p;
        const Json* sel = find(m, "material");
        const std::string sp = member(p, "material");
        if (!sel) r.fail(sp, "missing (required: a material name or glTF index)");
        if (sel->is_string())
            a.material = sel->get<std::string>();
        else if (sel->is_number_unsigned())
            a.material = static_cast<std::size_t>(sel->get<std::uint64_t>());
        else
            r.fail(sp, "expected a material name or a non-negative index, got " + describe(*sel));
        // The slots an overlay binds (not the extension slots; onlyKeys above refuses them).
        for (noisejson::Slot slot : {noisejson::Slot::BaseColor, noisejson::Slot::MetallicRoughness,
                                     noisejson::Slot::Normal}) {
            if (const Json* ref = find(m, noisejson::slotKey(slot))) {
                const std::string rp = member(p, noisejson::slotKey(slot));
                if (slot == noisejson::Slot::Normal) {
                    a.normalNoise = r.normalReference(*ref, rp, overlay.noises_.size(), "noises",
                                                      a.normalScale);
                    continue;
                }
                const int noise = r.reference(*ref, rp, overlay.noises_.size(), "noises");
                (slot == noisejson::Slot::BaseColor ? a.baseColorNoise : a.metallicRoughnessNoise) =
                    noise;
            }
        }
        if (const Json* f = find(m, "baseColorFactor")) {
            const std::string fp = member(p, "baseColorFactor");
            if (!f->is_array() || f->size() != 4)
                r.fail(fp, "expected 4 numbers [r, g, b, a], got " + describe(*f));
            glm::vec4 c;
            for (std::size_t k = 0; k < 4; ++k)
                c[k] = unitNumber(r, (*f)[k], element(fp, k));
            a.baseColorFactor = c;
        }
        if (const Json* f = find(m, "metallicFactor"))
            a.metallicFactor = unitNumber(r, *f, member(p, "metallicFactor"));
        if (const Json* f = find(m, "roughnessFactor"))
            a.roughnessFactor = unitNumber(r, *f, member(p, "roughnessFactor"));
        if (a.baseColorNoise < 0 && a.metallicRoughnessNoise < 0 && a.normalNoise < 0 &&
            !a.baseColorFactor && !a.metallicFactor && !a.roughnessFactor)
            r.fail(p,
                   "assigns nothing (give baseColorTexture, metallicRoughnessTexture, "
                   "normalTexture or a factor)");
        overlay.assignments_.push_back(std::move(a));
    }
    return overlay;
}

void NoiseOverlay::apply(Scene& scene) const {
    const noisejson::Reader r(file_.string());
    // Resolve every selector before touching the scene, so a bad one leaves it as it was.
    std::vector<std::vector<std::size_t>> targets;
    for (const Assignment& a : assignments_) {
        std::string problem;
        targets.push_back(select(scene, a, &problem));
        if (targets.back().empty()) r.fail(member(a.field, "material"), problem);
        for (std::size_t m : targets.back())
            for (const auto& [slot, noise] :
                 {std::pair(noisejson::Slot::BaseColor, a.baseColorNoise),
                  std::pair(noisejson::Slot::MetallicRoughness, a.metallicRoughnessNoise),
                  std::pair(noisejson::Slot::Normal, a.normalNoise)})
                if (noise >= 0) {
                    const NoiseTexture& n = noises_[static_cast<std::size_t>(noise)];
                    const std::string field = element("noises", static_cast<std::size_t>(noise));
                    noisejson::requireSlotOutput(scene, r, m, slot, n, field);
                    noisejson::requireMeshInputs(scene, r, m, slot, n, field);
                }
    }
    const int offset = static_cast<int>(scene.noises.size());
    for (const NoiseTexture& n : noises_)
        scene.noises.push_back(n);
    for (std::size_t k = 0; k < assignments_.size(); ++k) {
        const Assignment& a = assignments_[k];
        for (std::size_t m : targets[k]) {
            if (a.baseColorNoise >= 0)
                noisejson::bindNoise(scene, m, noisejson::Slot::BaseColor,
                                     offset + a.baseColorNoise);
            if (a.metallicRoughnessNoise >= 0)
                noisejson::bindNoise(scene, m, noisejson::Slot::MetallicRoughness,
                                     offset + a.metallicRoughnessNoise);
            if (a.normalNoise >= 0)
                noisejson::bindNoise(scene, m, noisejson::Slot::Normal, offset + a.normalNoise,
                                     a.normalScale);
            Material& mat = scene.materials[m];
            if (a.baseColorFactor) mat.baseColorFactor = *a.baseColorFactor;
            if (a.metallicFactor) mat.metallicFactor = *a.metallicFactor;
            if (a.roughnessFactor) mat.roughnessFactor = *a.roughnessFactor;
        }
    }
}

void applyNoiseOverlay(Scene& scene, const std::filesystem::path& file) {
    NoiseOverlay::load(file).apply(scene);
}

}  // namespace gabortrace
