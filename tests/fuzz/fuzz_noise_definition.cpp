// libFuzzer target: one noise definition object (the JSON of a GABORTRACE_gabor_noise entry or
// of an overlay's "noises" element, docs/gltf-extension.md), read and validated by
// noisejson::Reader, then evaluated at fixed points and footprints that span the cases the
// renderer meets: the point itself, small and huge footprints, a needle-thin one, far from
// the origin. Every texel must be finite and within [0, 1], as a validated output promises.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "fuzz_support.h"
#include "scene/json_text.h"
#include "scene/noise_json.h"
#include "texture/noise_texture.h"

namespace {

using namespace gabortrace;

void checkTexel(const glm::vec3& texel) {
    for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(texel[c]) || texel[c] < 0.0f || texel[c] > 1.0f)
            fuzz::finding("a noise texel outside [0, 1]: " + std::to_string(texel[c]));
    }
}

void probe(const NoiseTexture& noise) {
    const glm::vec2 points[] = {{0.0f, 0.0f}, {0.37f, 0.61f}, {-12.5f, 3.25f}, {4.0e3f, -7.0e3f}};
    const glm::mat2 footprints[] = {glm::mat2(0.0f), glm::mat2(1e-3f),
                                    glm::mat2(1e-2f, 0.0f, 0.0f, 1e-6f), glm::mat2(2.0f),
                                    glm::mat2(1e-3f, 1e-3f, 1e-3f, 1e-3f)};
    for (const glm::vec2& uv : points) {
        for (const glm::mat2& J : footprints) {
            for (TextureFilter filter : {TextureFilter::None, TextureFilter::Analytic}) {
                if (noise.space() == NoiseSpace::Uv) {
                    checkTexel(noise.evaluate(uv, J, filter, 0.5f));
                } else {
                    NoiseGeometry g;
                    g.p = glm::vec3(uv, 0.25f * uv.x - uv.y);
                    g.normal = glm::normalize(glm::vec3(0.2f, 1.0f, -0.3f));
                    g.tangent = glm::vec3(1.0f, 0.0f, 0.0f);
                    g.dpdx = glm::vec3(J[0], 0.0f);
                    g.dpdy = glm::vec3(0.0f, J[1]);
                    checkTexel(noise.evaluate(g, filter, 0.5f));
                }
            }
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    std::string problem;
    const auto json = jsontext::parse(text, problem);
    if (!json) {
        if (problem.empty() || problem.find('\n') != std::string::npos)
            fuzz::finding("a JSON problem that is not one line: " + problem);
        return 0;
    }
    const noisejson::Reader reader("noise.json");
    try {
        probe(reader.definition(*json, "noise"));
    } catch (const std::exception& e) {
        fuzz::checkRefusal(e);
    }
    return 0;
}
