#include "output/render_output.h"

#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <vector>

#include "scene/resources.h"

namespace OCIO = OCIO_NAMESPACE;

namespace gabortrace {

namespace {
constexpr float kHalfMax = 65504.0f;
}  // namespace

ImageSpecOut renderExrSpec(const Film& film, bool half, const Metadata& metadata) {
    ImageSpecOut spec;
    spec.width = film.window().width();
    spec.height = film.window().height();
    spec.x = film.window().x0;
    spec.y = film.window().y0;
    spec.fullWidth = film.fullWidth();
    spec.fullHeight = film.fullHeight();
    spec.channels = Film::channelNames();
    spec.type = half ? PixelType::Half : PixelType::Float;
    if (half) {
        // Half counts only to 2048 exactly.
        spec.channelTypes.assign(spec.channels.size(), PixelType::Half);
        for (std::size_t c = 0; c < spec.channels.size(); ++c) {
            if (spec.channels[c] == "sampleCount") spec.channelTypes[c] = PixelType::Float;
        }
    }
    spec.metadata = metadata;
    spec.metadata.set("oiio:ColorSpace", "lin_rec709");
    return spec;
}

std::vector<float> renderExrPixels(const Film& film, const ImageSpecOut& spec) {
    std::vector<float> pixels = film.resolve();
    if (!spec.channelTypes.empty()) {
        // Half tops out at 65504: a larger value (the footprint of a pixel at a grazing
        // horizon) is saturated rather than written as infinity.
        const std::size_t nc = Film::channelNames().size();
        for (std::size_t i = 0; i < pixels.size(); ++i) {
            if (spec.channelTypes[i % nc] == PixelType::Half)
                pixels[i] = std::clamp(pixels[i], -kHalfMax, kHalfMax);
        }
    }
    return pixels;
}

StagedFile stageRenderExr(const std::filesystem::path& path, const Film& film, bool half,
                          const Metadata& metadata) {
    const ImageSpecOut spec = renderExrSpec(film, half, metadata);
    return stageImage(path, spec, renderExrPixels(film, spec));
}

void writeRenderExr(const std::filesystem::path& path, const Film& film, bool half,
                    const Metadata& metadata) {
    stageRenderExr(path, film, half, metadata).commit();
}

std::string newRenderId() {
    std::random_device device;
    std::uint64_t bits[2];
    for (std::uint64_t& b : bits)
        b = (static_cast<std::uint64_t>(device()) << 32) ^ device() ^
            static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
    char text[33];
    std::snprintf(text, sizeof text, "%016llx%016llx", static_cast<unsigned long long>(bits[0]),
                  static_cast<unsigned long long>(bits[1]));
    return text;
}

std::string writeRenderPair(const std::filesystem::path& exr, const std::filesystem::path& png,
                            const Film& film, bool half, Metadata metadata) {
    const std::string id = newRenderId();
    metadata.set("gabortrace:renderId", id);
    Metadata previewMetadata;
    previewMetadata.set("gabortrace:renderId", id);
    StagedFile exrFile = stageRenderExr(exr, film, half, metadata);
    StagedFile pngFile = stagePreviewPng(png, film, previewMetadata);
    exrFile.commit();
    pngFile.commit();
    return id;
}

std::filesystem::path defaultOcioConfigPath() {
    if (const char* env = std::getenv("OCIO"); env && *env) return env;
    return scenesDirectory() / "ocio" / "config.ocio";
}

std::filesystem::path previewPathFor(const std::filesystem::path& exr) {
    std::filesystem::path p = exr;
    p.replace_extension(".png");
    return p;
}

namespace {

// The OCIO display transform of the film's beauty; `description` says which.
std::vector<float> previewPixels(const Film& film, const std::filesystem::path& ocioConfig,
                                 std::string& description) {
    const std::filesystem::path configPath =
        ocioConfig.empty() ? defaultOcioConfigPath() : ocioConfig;
    const int w = film.window().width(), h = film.window().height();
    std::vector<float> rgb(static_cast<std::size_t>(w) * h * 3);
    const std::vector<float> layers = film.resolve();
    const std::size_t nc = Film::channelNames().size();
    for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h; ++i) {
        for (int c = 0; c < 3; ++c)
            rgb[3 * i + c] = layers[i * nc + c];
    }
    description = applyDisplayTransform(rgb, w, h, configPath);
    return rgb;
}

}  // namespace

std::string applyDisplayTransform(std::vector<float>& rgb, int w, int h,
                                  const std::filesystem::path& ocioConfig) {
    const std::filesystem::path configPath =
        ocioConfig.empty() ? defaultOcioConfigPath() : ocioConfig;
    std::string description;
    try {
        OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(configPath.c_str());
        const char* display = config->getDefaultDisplay();
        const char* view = config->getDefaultView(display);
        OCIO::DisplayViewTransformRcPtr t = OCIO::DisplayViewTransform::Create();
        t->setSrc(OCIO::ROLE_SCENE_LINEAR);
        t->setDisplay(display);
        t->setView(view);
        OCIO::ConstProcessorRcPtr processor = config->getProcessor(t);
        OCIO::ConstCPUProcessorRcPtr cpu = processor->getDefaultCPUProcessor();
        OCIO::PackedImageDesc desc(rgb.data(), w, h, 3);
        cpu->apply(desc);
        description = configPath.string() + ": scene_linear -> " + display + " / " + view;
    } catch (const OCIO::Exception& e) {
        throw std::runtime_error(configPath.string() + ": OpenColorIO: " + e.what());
    }
    return description;
}

namespace {

StagedFile stagePreview(const std::filesystem::path& path, const Film& film,
                        const std::filesystem::path& ocioConfig, const Metadata& metadata,
                        std::string* description) {
    std::string what;
    const std::vector<float> rgb = previewPixels(film, ocioConfig, what);
    ImageSpecOut spec;
    spec.width = film.window().width();
    spec.height = film.window().height();
    spec.channels = {"R", "G", "B"};
    spec.type = PixelType::UInt8;
    spec.metadata = metadata;
    StagedFile staged = stageImage(path, spec, rgb);
    if (description) *description = what;
    return staged;
}

}  // namespace

StagedFile stagePreviewPng(const std::filesystem::path& path, const Film& film,
                           const Metadata& metadata, std::string* description) {
    return stagePreview(path, film, {}, metadata, description);
}

std::string writePreviewPng(const std::filesystem::path& path, const Film& film,
                            const std::filesystem::path& ocioConfig) {
    std::string description;
    stagePreview(path, film, ocioConfig, {}, &description).commit();
    return description;
}

}  // namespace gabortrace
