// Environment light: radiance arriving from infinitely far away, stored as a lat-long
// (equirectangular) image and importance sampled by a 2D piecewise-constant distribution
// over its pixels weighted by luminance and sin(theta). Mapping: +Y is up; the image's
// centre column looks along -Z and columns to its right turn toward +X.
#pragma once

#include <filesystem>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "sampling/distribution.h"

namespace gabortrace {

class Environment {
public:
    // `rgb`: width x height linear RGB triples, row 0 at the top (+Y).
    Environment(std::vector<float> rgb, int width, int height);

    static Environment uniform(const glm::vec3& radiance);
    // A lat-long EXR or HDR (anything OpenImageIO reads). Throws std::runtime_error naming
    // the file when it cannot be read or has no pixels.
    static Environment fromFile(const std::filesystem::path& path);
    // The sky used when a scene has no lights at all: a soft white-to-blue sky over a grey
    // ground, bright enough (about 1) that every surface is visible.
    static Environment defaultSky();

    glm::vec3 eval(const glm::vec3& direction) const;
    // Radiance and the density pdf() would give, from one direction-to-uv mapping.
    glm::vec3 eval(const glm::vec3& direction, float* pdf) const;
    // A direction drawn with density `pdf` (solid angle) close to proportional to radiance,
    // and the radiance from it when `radiance` is given.
    glm::vec3 sample(glm::vec2 u, float* pdf, glm::vec3* radiance = nullptr) const;
    float pdf(const glm::vec3& direction) const;

    // Mean radiance luminance over the sphere (for light selection).
    float averageLuminance() const { return averageLuminance_; }
    // Every pixel within 0.1% of the same colour: light sampling could only add variance to
    // BSDF sampling (which then integrates it exactly per direction), so LightSet leaves such
    // an environment to the BSDF alone, as Cycles does with a constant world.
    bool constant() const { return constant_; }
    int width() const { return width_; }
    int height() const { return height_; }

    static glm::vec2 directionToUv(const glm::vec3& d);
    static glm::vec3 uvToDirection(glm::vec2 uv);

private:
    glm::vec3 lookup(glm::vec2 uv) const;
    float pdfAt(glm::vec2 uv) const;

    std::vector<float> rgb_;
    int width_, height_;
    Distribution2D distribution_;
    float averageLuminance_ = 0.0f;
    bool constant_ = false;
    bool uniform_ = false;  // every texel equal to uniformRadiance_
    glm::vec3 uniformRadiance_{0.0f};
};

}  // namespace gabortrace
