#include "aliasing/plane_images.h"

#include <algorithm>
#include <utility>

#include <fmt/core.h>

#include "output/noise_image.h"

namespace gabortrace {

namespace {

// Display colour of pixels above the horizon (sRGB-encoded), so the sky never reads as noise.
constexpr float kSky[3] = {0.62f, 0.74f, 0.88f};

// Grey display values where the plane is, the sky colour elsewhere: 3 channels.
std::vector<float> displayPixels(const PlaneImage& img, const std::vector<float>& grey) {
    std::vector<float> rgb(grey.size() * 3);
    for (std::size_t p = 0; p < grey.size(); ++p) {
        for (int c = 0; c < 3; ++c)
            rgb[3 * p + c] = img.sky[p] ? kSky[c] : grey[p];
    }
    return rgb;
}

}  // namespace

std::string planeViewFlags(const PlaneView& v) {
    return fmt::format("--height {} --pitch {} --fov {} --scale {} --res {} {}", v.height,
                       v.pitchDegrees, v.fovDegrees, v.scale, v.width, v.heightPixels);
}

Metadata planeMetadata(const PlaneImageInfo& info) {
    Metadata m;
    m.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
    m.set("gabortrace:commandLine", info.commandLine);
    m.set("gabortrace:plane", info.view);
    m.set("gabor:parameters", info.noiseParameters);
    m.set("gabortrace:filter", info.filter);
    m.set("gabortrace:spp", info.spp);
    m.set("gabortrace:pixelFilterSigma", info.pixelFilterSigma);
    m.set("gabor:analyticVariance", info.noiseSigma * info.noiseSigma);
    m.set("gabortrace:renderSeconds", info.seconds);
    m.set("gabortrace:sky", std::string("pixels above the horizon hold 0"));
    return m;
}

void writePlaneExr(const std::filesystem::path& path, std::span<const float> values, int w, int h,
                   Metadata metadata) {
    ImageSpecOut spec;
    spec.width = w;
    spec.height = h;
    spec.channels = {"Y"};
    spec.type = PixelType::Float;
    spec.metadata = std::move(metadata);
    writeImageAtomic(path, spec, values);
}

void writePlanePng(const std::filesystem::path& path, std::span<const float> rgb, int w, int h) {
    ImageSpecOut spec;
    spec.width = w;
    spec.height = h;
    spec.channels = {"R", "G", "B"};
    spec.type = PixelType::UInt8;
    spec.metadata.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
    writeImageAtomic(path, spec, rgb);
}

std::vector<float> noiseDisplay(const PlaneImage& img, double sigma) {
    std::vector<float> grey(img.values.size());
    for (std::size_t p = 0; p < grey.size(); ++p)
        grey[p] = displayValue(img.values[p], sigma);
    return displayPixels(img, grey);
}

std::vector<float> errorDisplay(const PlaneImage& img, std::span<const float> absError,
                                double sigma) {
    std::vector<float> grey(absError.size());
    for (std::size_t p = 0; p < grey.size(); ++p) {
        grey[p] = static_cast<float>(std::clamp(absError[p] / sigma, 0.0, 1.0));
    }
    return displayPixels(img, grey);
}

}  // namespace gabortrace
