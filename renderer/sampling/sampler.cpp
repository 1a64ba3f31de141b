#include "sampling/sampler.h"

namespace gabortrace {

std::string_view toString(SamplerKind kind) {
    return kind == SamplerKind::Sobol ? "sobol" : "independent";
}

std::optional<SamplerKind> parseSamplerKind(std::string_view name) {
    if (name == "sobol") return SamplerKind::Sobol;
    if (name == "independent") return SamplerKind::Independent;
    return std::nullopt;
}

}  // namespace gabortrace
