#include "render/environment.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sampling/sampling.h"

namespace gabortrace {

Environment::Environment(std::vector<float> rgb, int width, int height)
    : rgb_(std::move(rgb)), width_(width), height_(height) {
    if (width <= 0 || height <= 0 ||
        rgb_.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
        throw std::invalid_argument("Environment: pixel buffer does not match its size");
    }
    for (float& v : rgb_) {
        if (!std::isfinite(v) || v < 0.0f) v = 0.0f;
    }
    float lo[3] = {rgb_[0], rgb_[1], rgb_[2]}, hi[3] = {rgb_[0], rgb_[1], rgb_[2]};
    for (std::size_t i = 0; i < rgb_.size(); i += 3) {
        for (int c = 0; c < 3; ++c) {
            lo[c] = std::min(lo[c], rgb_[i + c]);
            hi[c] = std::max(hi[c], rgb_[i + c]);
        }
    }
    // Every texel the same: eval() needs no lookup (white furnaces, --env-constant).
    uniform_ = true;
    for (std::size_t i = 3; i < rgb_.size() && uniform_; ++i)
        uniform_ = rgb_[i] == rgb_[i % 3];
    uniformRadiance_ = glm::vec3(rgb_[0], rgb_[1], rgb_[2]);
    constant_ = true;
    for (int c = 0; c < 3; ++c)
        constant_ = constant_ && hi[c] - lo[c] <= 1e-3f * std::max({hi[0], hi[1], hi[2]});
    std::vector<float> lum(static_cast<std::size_t>(width) * height);
    double sum = 0.0, solidAngle = 0.0;
    for (int y = 0; y < height; ++y) {
        const float sinTheta = std::sin(kPi * (static_cast<float>(y) + 0.5f) / height);
        for (int x = 0; x < width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * width + x;
            lum[i] = luminance({rgb_[3 * i], rgb_[3 * i + 1], rgb_[3 * i + 2]});
            sum += static_cast<double>(lum[i]) * sinTheta;
            solidAngle += sinTheta;
        }
    }
    // eval() interpolates bilinearly, so inside a pixel the radiance can reach its
    // neighbours' values. Weighting each pixel by the brightest of its 3x3 neighbourhood
    // keeps radiance / pdf bounded next to a small bright source (no fireflies from the
    // dim side of a sun's edge) at the price of a little over-sampling around it.
    std::vector<float> weights(lum.size());
    for (int y = 0; y < height; ++y) {
        const float sinTheta = std::sin(kPi * (static_cast<float>(y) + 0.5f) / height);
        for (int x = 0; x < width; ++x) {
            float m = 0.0f;
            for (int dy = -1; dy <= 1; ++dy) {
                const int yy = std::clamp(y + dy, 0, height - 1);
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = ((x + dx) % width + width) % width;
                    m = std::max(m, lum[static_cast<std::size_t>(yy) * width + xx]);
                }
            }
            weights[static_cast<std::size_t>(y) * width + x] = m * sinTheta;
        }
    }
    averageLuminance_ = solidAngle > 0.0 ? static_cast<float>(sum / solidAngle) : 0.0f;
    distribution_ = Distribution2D(weights, width, height);
}

Environment Environment::uniform(const glm::vec3& radiance) {
    // Several rows so that the sin(theta) weighting follows the sphere closely.
    const int w = 8, h = 64;
    std::vector<float> rgb(static_cast<std::size_t>(w) * h * 3);
    for (std::size_t i = 0; i < rgb.size(); i += 3) {
        rgb[i] = radiance.r;
        rgb[i + 1] = radiance.g;
        rgb[i + 2] = radiance.b;
    }
    return Environment(std::move(rgb), w, h);
}

Environment Environment::fromFile(const std::filesystem::path& path) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) {
        throw std::runtime_error(path.string() + ": cannot read environment image (" +
                                 OIIO::geterror() + ")");
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 ||
        static_cast<long long>(spec.width) * spec.height > (1LL << 28)) {
        throw std::runtime_error(path.string() + ": environment image has an unusable size");
    }
    const int nc = spec.nchannels;
    std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height * nc);
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, pixels.data())) {
        throw std::runtime_error(path.string() + ": cannot read environment pixels (" +
                                 in->geterror() + ")");
    }
    std::vector<float> rgb(static_cast<std::size_t>(spec.width) * spec.height * 3);
    for (std::size_t i = 0; i < rgb.size() / 3; ++i) {
        for (int c = 0; c < 3; ++c)
            rgb[3 * i + c] = pixels[i * nc + (nc >= 3 ? c : 0)];
    }
    return Environment(std::move(rgb), spec.width, spec.height);
}

Environment Environment::defaultSky() {
    const int w = 128, h = 64;
    std::vector<float> rgb(static_cast<std::size_t>(w) * h * 3);
    const glm::vec3 zenith(0.45f, 0.62f, 1.0f), horizon(1.0f, 1.0f, 1.0f),
        ground(0.3f, 0.28f, 0.26f);
    for (int y = 0; y < h; ++y) {
        const float up = std::cos(kPi * (static_cast<float>(y) + 0.5f) / h);
        const glm::vec3 c = up >= 0.0f ? horizon + (zenith - horizon) * std::sqrt(up)
                                       : ground + (horizon - ground) * std::exp(8.0f * up);
        for (int x = 0; x < w; ++x) {
            const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 3;
            rgb[i] = c.r;
            rgb[i + 1] = c.g;
            rgb[i + 2] = c.b;
        }
    }
    return Environment(std::move(rgb), w, h);
}

glm::vec2 Environment::directionToUv(const glm::vec3& d) {
    const float phi = std::atan2(d.x, -d.z);
    const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
    float u = 0.5f + phi / (2.0f * kPi);
    if (u >= 1.0f) u -= 1.0f;
    return {u, theta / kPi};
}

glm::vec3 Environment::uvToDirection(glm::vec2 uv) {
    const float phi = 2.0f * kPi * (uv.x - 0.5f);
    const float theta = kPi * uv.y;
    const float s = std::sin(theta);
    return {s * std::sin(phi), std::cos(theta), -s * std::cos(phi)};
}

glm::vec3 Environment::lookup(glm::vec2 uv) const {
    // Bilinear between pixel centres, wrapping in longitude and clamping at the poles.
    const float x = uv.x * width_ - 0.5f;
    const float y = std::clamp(uv.y * height_ - 0.5f, 0.0f, height_ - 1.0f);
    const int fx0 = static_cast<int>(std::floor(x));
    const float fx = x - fx0;
    const int x0 = fx0 < 0 ? fx0 + width_ : (fx0 >= width_ ? fx0 - width_ : fx0);
    const int x1 = x0 + 1 == width_ ? 0 : x0 + 1;
    const int y0 = std::min(static_cast<int>(y), height_ - 1);
    const int y1 = std::min(y0 + 1, height_ - 1);
    const float fy = y - y0;
    auto px = [&](int xi, int yi) {
        const float* p = &rgb_[(static_cast<std::size_t>(yi) * width_ + xi) * 3];
        return glm::vec3(p[0], p[1], p[2]);
    };
    return (1.0f - fy) * ((1.0f - fx) * px(x0, y0) + fx * px(x1, y0)) +
           fy * ((1.0f - fx) * px(x0, y1) + fx * px(x1, y1));
}

float Environment::pdfAt(glm::vec2 uv) const {
    const float sinTheta = std::sin(kPi * uv.y);
    if (!(sinTheta > 0.0f)) return 0.0f;
    return distribution_.pdf(uv) / (2.0f * kPi * kPi * sinTheta);
}

glm::vec3 Environment::eval(const glm::vec3& direction) const {
    if (uniform_) return uniformRadiance_;
    return lookup(directionToUv(direction));
}

glm::vec3 Environment::eval(const glm::vec3& direction, float* pdf) const {
    const glm::vec2 uv = directionToUv(direction);
    *pdf = pdfAt(uv);
    return uniform_ ? uniformRadiance_ : lookup(uv);
}

glm::vec3 Environment::sample(glm::vec2 u, float* pdf, glm::vec3* radiance) const {
    float pdfUv = 0.0f;
    const glm::vec3 d = uvToDirection(distribution_.sample(u, &pdfUv));
    // Density and radiance of the direction as pdf() and eval() see it: a sample on a texel's
    // edge (stratified numbers land on such binary fractions) can round into the neighbour,
    // and MIS needs both densities to agree.
    const glm::vec3 le = eval(d, pdf);
    if (radiance) *radiance = le;
    return d;
}

float Environment::pdf(const glm::vec3& direction) const {
    return pdfAt(directionToUv(direction));
}

}  // namespace gabortrace
