#include "output/render_output.h"

#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "scene/resources.h"

namespace OCIO = OCIO_NAMESPACE;

namespace gabortrace {

namespace {
constexpr float kHalfMax = 65504.0f;
}

void writeRenderExr(const std::filesystem::path& path, const Film& film, bool half,
                    const Metadata& metadata) {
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
    std::vector<float> pixels = film.resolve();
    if (half) {
        // Half tops out at 65504: a larger value (the footprint of a pixel at a grazing
        // horizon) is saturated rather than written as infinity.
        const std::size_t nc = spec.channels.size();
        for (std::size_t i = 0; i < pixels.size(); ++i) {
            if (spec.channelTypes[i % nc] == PixelType::Half)
                pixels[i] = std::clamp(pixels[i], -kHalfMax, kHalfMax);
        }
    }
    writeImageAtomic(path, spec, pixels);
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

std::string writePreviewPng(const std::filesystem::path& path, const Film& film,
                            const std::filesystem::path& ocioConfig) {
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
    ImageSpecOut spec;
    spec.width = w;
    spec.height = h;
    spec.channels = {"R", "G", "B"};
    spec.type = PixelType::UInt8;
    writeImageAtomic(path, spec, rgb);
    return description;
}

}  // namespace gabortrace
