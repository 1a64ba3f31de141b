#include "explore/snippets.h"

#include <algorithm>

#include <fmt/core.h>

#include "texture/color_ramp.h"

namespace gabortrace::explore {
namespace {

using Json = nlohmann::json;

Json materialSelector(const MaterialTarget& t) {
    if (const auto* index = std::get_if<std::size_t>(&t.material)) return Json(*index);
    return Json(std::get<std::string>(t.material));
}

// The slot's reference to noise 0, in an overlay or in the material's extension object alike.
Json slotReference(const MaterialTarget& t) {
    Json ref = Json::object();
    ref["noise"] = 0;
    if (t.relief()) ref["scale"] = t.normalScale;
    return ref;
}

}  // namespace

Json noiseDefinition(const gabor::GaborParams& p, const MaterialTarget& target,
                     const std::optional<ColorRamp>& ramp) {
    Json d = Json::object();
    d["type"] = std::string(gabor::toString(p.type));
    d["K"] = p.K;
    d["a"] = p.a;
    if (p.type == gabor::NoiseType::BandLimited) {
        d["F0Range"] = Json::array({p.F0Min, p.F0Max});
        d["w0Range"] = Json::array({p.w0Min, p.w0Max});
    } else {
        d["F0"] = p.F0;
        if (p.type == gabor::NoiseType::Anisotropic) d["w0"] = p.w0;
    }
    d["impulses"] = p.impulsesPerKernel;
    d["seed"] = p.seed;
    d["seeding"] = std::string(gabor::toString(p.seeding));
    // Only when smooth, so that the default's snippets stay as they were.
    if (p.window != gabor::Window::Truncated) d["window"] = std::string(gabor::toString(p.window));
    d["uvScale"] = target.uvScale;
    Json output = Json::object();
    if (target.relief()) {
        output["height"] = target.height;
    } else if (ramp) {
        // Ramp stops are display (sRGB-encoded) colours; the extension's are linear.
        Json stops = Json::array();
        for (const ColorRamp::Stop& s : ramp->stops()) {
            Json rgb = Json::array();
            for (int c = 0; c < 3; ++c)
                rgb.push_back(srgbToLinear(s.color[c]));
            stops.push_back(Json::array({s.position, rgb}));
        }
        output["ramp"] = stops;
    } else {
        output["range"] = Json::array({0.0, 1.0});
    }
    d["output"] = output;
    return d;
}

Json overlayDocument(const Json& definition, const MaterialTarget& target) {
    Json assignment = Json::object();
    assignment["material"] = materialSelector(target);
    assignment[target.slot] = slotReference(target);
    Json doc = Json::object();
    doc["noises"] = Json::array({definition});
    doc["materials"] = Json::array({assignment});
    return doc;
}

Json extensionSnippet(const Json& definition, const MaterialTarget& target) {
    const std::string ext = "GABORTRACE_gabor_noise";
    Json noises = Json::object();
    noises["noises"] = Json::array({definition});
    Json extensions = Json::object();
    extensions[ext] = noises;
    Json slots = Json::object();
    slots[target.slot] = slotReference(target);
    Json materialExt = Json::object();
    materialExt[ext] = slots;
    Json material = Json::object();
    if (const auto* name = std::get_if<std::string>(&target.material)) {
        material["name"] = *name;
    } else {
        material["extras"] = Json::object();
        material["extras"]["note"] =
            fmt::format("merge into materials[{}]", std::get<std::size_t>(target.material));
    }
    material["extensions"] = materialExt;
    Json doc = Json::object();
    doc["extensionsUsed"] = Json::array({ext});
    doc["extensions"] = extensions;
    doc["materials"] = Json::array({material});
    return doc;
}

std::string shellQuote(const std::string& word) {
    const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '-' || c == '_' || c == '.' || c == '/' || c == ':' || c == ',' || c == '=' ||
               c == '+';
    });
    if (plain) return word;
    std::string q = "'";
    for (char c : word)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string noiseCommandLine(const gabor::GaborParams& params, const NoiseImageSettings& image,
                             const Colouring& colouring) {
    std::string s = "gabortrace noise " + noiseFlagsString(params) +
                    fmt::format(" --res {} {} --scale {}", image.width, image.height, image.scale);
    if (colouring.colormap) s += " --colormap " + shellQuote(*colouring.colormap);
    if (colouring.ramp) s += " --ramp " + shellQuote(*colouring.ramp);
    return s + " --spectrum spectrum.png -o noise.png";
}

std::string renderCommandLine(const std::string& scene, const std::string& overlayFile) {
    std::string s = "gabortrace render";
    if (!scene.empty()) s += " " + shellQuote(scene);
    return s + " --overlay " + shellQuote(overlayFile) + " -o render.exr";
}

}  // namespace gabortrace::explore
