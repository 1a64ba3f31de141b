#include "aliasing/plane_render.h"

#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "gabor/filter.h"
#include "aliasing/plane_sampling.h"

namespace gabortrace {
namespace {

// Beyond 2^24 kernel radii a float position has no fraction of a cell left.
bool usable(glm::dvec2 x, double radius) {
    const double limit = 0x1p24 * radius;
    return std::abs(x.x) < limit && std::abs(x.y) < limit;
}

}  // namespace

PlaneImage renderPlane(const PlaneCamera& camera, const gabor::GaborNoise& noise,
                       const PlaneRenderSettings& s) {
    if (s.samplesPerPixel < 1) throw std::invalid_argument("samples per pixel must be >= 1");
    if (s.filter == PlaneFilter::Analytic && s.samplesPerPixel != 1) {
        throw std::invalid_argument("analytic filtering takes 1 sample per pixel");
    }
    if (!std::isfinite(s.sigmaPixels) || s.sigmaPixels < 0.0) {
        throw std::invalid_argument("the pixel filter's sigma must be finite and >= 0");
    }
    const PlaneView& view = camera.view();
    PlaneImage img;
    img.width = view.width;
    img.height = view.heightPixels;
    const auto pixels = static_cast<std::size_t>(img.width) * img.height;
    img.values.assign(pixels, 0.0f);
    img.sky.assign(pixels, 0);
    const double radius = noise.radius();
    gabor::FilterOptions options;
    options.sigmaPixels = s.sigmaPixels;

    const std::vector<glm::dvec2> offsets =
        s.filter == PlaneFilter::None
            ? pixelFilterOffsets(s.samplesPerPixel, s.sampleSeed, s.sigmaPixels)
            : std::vector<glm::dvec2>{};
    tbb::parallel_for(0, img.height, [&](int j) {
        for (int i = 0; i < img.width; ++i) {
            const std::size_t p = static_cast<std::size_t>(j) * img.width + i;
            const glm::dvec2 centre(i + 0.5, j + 0.5);
            const auto hit = camera.noisePoint(centre);
            if (!hit) {
                img.sky[p] = 1;
                continue;
            }
            if (s.filter == PlaneFilter::Analytic) {
                if (!usable(*hit, radius)) continue;
                const glm::mat2 J(camera.jacobian(centre));
                img.values[p] = gabor::evaluateFiltered(noise, glm::vec2(*hit), J, options);
                continue;
            }
            double sum = 0.0;
            for (const glm::dvec2& o : offsets) {
                const auto x = camera.noisePoint(centre + o);
                if (x && usable(*x, radius)) sum += noise.evaluate(glm::vec2(*x));
            }
            img.values[p] = static_cast<float>(sum / s.samplesPerPixel);
        }
    });
    return img;
}

std::vector<std::uint8_t> planeMetricMask(const PlaneCamera& camera, double sigmaPixels) {
    const PlaneView& view = camera.view();
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(view.width) * view.heightPixels, 0);
    const double margin = 4.0 * sigmaPixels;
    for (int j = 0; j < view.heightPixels; ++j) {
        const bool counts = camera.pixelsBelowHorizon(glm::dvec2(0.5, j + 0.5)) >= margin;
        for (int i = 0; i < view.width; ++i) {
            mask[static_cast<std::size_t>(j) * view.width + i] = counts ? 1 : 0;
        }
    }
    return mask;
}

std::vector<double> planeDistances(const PlaneCamera& camera, std::span<const std::uint8_t> mask) {
    const PlaneView& view = camera.view();
    std::vector<double> d(static_cast<std::size_t>(view.width) * view.heightPixels,
                          std::numeric_limits<double>::quiet_NaN());
    for (int j = 0; j < view.heightPixels; ++j) {
        for (int i = 0; i < view.width; ++i) {
            const std::size_t p = static_cast<std::size_t>(j) * view.width + i;
            if (mask[p]) d[p] = camera.distance(glm::dvec2(i + 0.5, j + 0.5));
        }
    }
    return d;
}

}  // namespace gabortrace
