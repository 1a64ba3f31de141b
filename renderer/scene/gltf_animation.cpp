// glTF animations evaluated at one time: each channel's sampler (STEP, LINEAR, CUBICSPLINE,
// as the glTF 2.0 specification's appendix C defines them; rotations by spherical linear
// interpolation along the shorter arc) overrides one node's translation, rotation, scale or
// morph weights.
#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "gltf_internal.h"

namespace gabortrace::gltf {
namespace {

constexpr unsigned kScalar = 1u << 1, kVec3 = 1u << 3, kVec4 = 1u << 4;
constexpr unsigned kNormalizedInts = kSnorm8 | kUnorm8 | kSnorm16 | kUnorm16;
constexpr AccessorRule kTimesRule{kScalar, kFloat};
constexpr AccessorRule kVectorRule{kVec3, kFloat};
constexpr AccessorRule kRotationRule{kVec4, kFloat | kNormalizedInts};
constexpr AccessorRule kWeightsRule{kScalar, kFloat | kNormalizedInts};

enum class Interpolation { Step, Linear, CubicSpline };

// glTF quaternions are (x, y, z, w); glm's constructor takes w first.
glm::quat quatAt(const float* v) {
    return glm::quat(v[3], v[0], v[1], v[2]);
}

glm::quat slerp(glm::quat a, glm::quat b, float t) {
    float d = glm::dot(a, b);
    // q and -q are one rotation: interpolate along the shorter arc.
    if (d < 0.0f) {
        b = -b;
        d = -d;
    }
    if (d > 0.9995f) return glm::normalize(a + t * (b - a));  // sin(theta) ~ 0
    const float theta = std::acos(std::min(d, 1.0f));
    const float s = std::sin(theta);
    return (std::sin((1.0f - t) * theta) / s) * a + (std::sin(t * theta) / s) * b;
}

class SamplerEvaluator {
public:
    SamplerEvaluator(const Context& ctx, const tinygltf::Model& model, int animation, int sampler,
                     const AccessorRule& rule, std::size_t width)
        : width_(width) {
        const tinygltf::AnimationSampler& s = model.animations[static_cast<std::size_t>(animation)]
                                                  .samplers[static_cast<std::size_t>(sampler)];
        field_ = fmt::format("animations[{}].samplers[{}]", animation, sampler);
        if (s.interpolation == "STEP")
            mode_ = Interpolation::Step;
        else if (s.interpolation == "LINEAR")
            mode_ = Interpolation::Linear;
        else if (s.interpolation == "CUBICSPLINE")
            mode_ = Interpolation::CubicSpline;
        else
            ctx.fail(field_ + ".interpolation",
                     fmt::format("'{}' is not STEP, LINEAR or CUBICSPLINE", s.interpolation));
        const FloatArray in = readFloatAccessor(ctx, model, s.input, field_ + ".input", kTimesRule);
        times_ = in.values;
        for (std::size_t k = 1; k < times_.size(); ++k)
            if (!(times_[k] > times_[k - 1]))
                ctx.fail(fmt::format("accessors[{}]", s.input),
                         fmt::format("key times are not strictly increasing ({} after {}; {})",
                                     times_[k], times_[k - 1], field_ + ".input"));
        const FloatArray out = readFloatAccessor(ctx, model, s.output, field_ + ".output", rule);
        values_ = out.values;
        const std::size_t perKey = width_ * (mode_ == Interpolation::CubicSpline ? 3 : 1);
        if (values_.size() != times_.size() * perKey)
            ctx.fail(field_ + ".output",
                     fmt::format("has {} values for {} keys of {} (expected {})", values_.size(),
                                 times_.size(), perKey, times_.size() * perKey));
    }

    bool cubic() const { return mode_ == Interpolation::CubicSpline; }

    // The key value k (for CUBICSPLINE the middle of its in-tangent, value, out-tangent).
    const float* value(std::size_t k) const {
        return &values_[cubic() ? (3 * k + 1) * width_ : k * width_];
    }
    const float* inTangent(std::size_t k) const { return &values_[3 * k * width_]; }
    const float* outTangent(std::size_t k) const { return &values_[(3 * k + 2) * width_]; }

    // The segment [k, k + 1] holding time t and the fraction u along it; u = 0 at or before
    // the first key and for a single key, and the last key when t is at or beyond it.
    void locate(double t, std::size_t& k, float& u, float& dt) const {
        u = 0.0f;
        dt = 0.0f;
        if (times_.size() == 1 || t <= times_.front()) {
            k = 0;
            return;
        }
        if (t >= times_.back()) {
            k = times_.size() - 1;
            return;
        }
        const auto next = std::upper_bound(times_.begin(), times_.end(), static_cast<float>(t));
        k = static_cast<std::size_t>(next - times_.begin()) - 1;
        dt = times_[k + 1] - times_[k];
        u = static_cast<float>((t - times_[k]) / dt);
        u = std::clamp(u, 0.0f, 1.0f);
    }

    // Componentwise interpolation (translation, scale, weights; and CUBICSPLINE rotations,
    // which are normalised afterwards).
    std::vector<float> evaluate(double t) const {
        std::size_t k;
        float u, dt;
        locate(t, k, u, dt);
        std::vector<float> out(value(k), value(k) + width_);
        if (u == 0.0f || mode_ == Interpolation::Step) return out;
        const float* a = value(k);
        const float* b = value(k + 1);
        if (mode_ == Interpolation::Linear) {
            for (std::size_t c = 0; c < width_; ++c)
                out[c] = a[c] + u * (b[c] - a[c]);
            return out;
        }
        // Hermite spline with tangents scaled by the segment's duration.
        const float u2 = u * u, u3 = u2 * u;
        const float h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
        const float h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
        const float* bk = outTangent(k);
        const float* ak1 = inTangent(k + 1);
        for (std::size_t c = 0; c < width_; ++c)
            out[c] = h00 * a[c] + h10 * dt * bk[c] + h01 * b[c] + h11 * dt * ak1[c];
        return out;
    }

    glm::quat rotation(double t) const {
        if (mode_ == Interpolation::Linear) {
            std::size_t k;
            float u, dt;
            locate(t, k, u, dt);
            if (u == 0.0f) return glm::normalize(quatAt(value(k)));
            return glm::normalize(
                slerp(glm::normalize(quatAt(value(k))), glm::normalize(quatAt(value(k + 1))), u));
        }
        const std::vector<float> v = evaluate(t);
        return glm::normalize(quatAt(v.data()));
    }

    const std::string& field() const { return field_; }

private:
    std::size_t width_;
    std::string field_;
    Interpolation mode_ = Interpolation::Linear;
    std::vector<float> times_, values_;
};

bool finiteVec(const std::vector<float>& v) {
    return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

}  // namespace

glm::mat4 NodePose::local() const {
    if (hasMatrix) return matrix;
    glm::mat4 trs = glm::mat4_cast(rotation);
    trs[0] *= scale.x;
    trs[1] *= scale.y;
    trs[2] *= scale.z;
    trs[3] = glm::vec4(translation, 1.0f);
    return trs;
}

int findAnimation(const Context& ctx, const tinygltf::Model& model, const std::string& selector) {
    for (std::size_t i = 0; i < model.animations.size(); ++i)
        if (model.animations[i].name == selector) return static_cast<int>(i);
    std::size_t index = 0;
    const auto [end, ec] =
        std::from_chars(selector.data(), selector.data() + selector.size(), index);
    if (ec == std::errc() && end == selector.data() + selector.size() &&
        index < model.animations.size())
        return static_cast<int>(index);
    std::string names;
    for (std::size_t i = 0; i < model.animations.size(); ++i)
        names += fmt::format("{}{} '{}'", i ? ", " : "", i, model.animations[i].name);
    ctx.fail("animations",
             model.animations.empty()
                 ? fmt::format("no animation '{}': the file has none", selector)
                 : fmt::format("no animation '{}' (the file has {})", selector, names));
}

void applyAnimation(const Context& ctx, const tinygltf::Model& model, int animation, double time,
                    const LoadedMeshes& meshes, std::vector<NodePose>& poses) {
    const tinygltf::Animation& anim = model.animations[static_cast<std::size_t>(animation)];
    for (std::size_t c = 0; c < anim.channels.size(); ++c) {
        const tinygltf::AnimationChannel& ch = anim.channels[c];
        const std::string field = fmt::format("animations[{}].channels[{}]", animation, c);
        if (ch.target_node < 0) continue;  // targets defined by extensions only
        if (static_cast<std::size_t>(ch.target_node) >= poses.size())
            ctx.fail(field + ".target.node",
                     fmt::format("index {} out of range ({} nodes)", ch.target_node, poses.size()));
        if (ch.sampler < 0 || static_cast<std::size_t>(ch.sampler) >= anim.samplers.size())
            ctx.fail(field + ".sampler", fmt::format("index {} out of range ({} samplers)",
                                                     ch.sampler, anim.samplers.size()));
        NodePose& pose = poses[static_cast<std::size_t>(ch.target_node)];
        const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(ch.target_node)];
        if (pose.hasMatrix)
            ctx.fail(field + ".target",
                     fmt::format("nodes[{}] has a matrix, which animations may not target",
                                 ch.target_node));
        const auto nonFinite = [&](const SamplerEvaluator& s) {
            ctx.fail(s.field() + ".output",
                     fmt::format("interpolates to a non-finite value at time {}", time));
        };
        if (ch.target_path == "translation" || ch.target_path == "scale") {
            const SamplerEvaluator s(ctx, model, animation, ch.sampler, kVectorRule, 3);
            const std::vector<float> v = s.evaluate(time);
            if (!finiteVec(v)) nonFinite(s);
            (ch.target_path == "translation" ? pose.translation : pose.scale) =
                glm::vec3(v[0], v[1], v[2]);
        } else if (ch.target_path == "rotation") {
            const SamplerEvaluator s(ctx, model, animation, ch.sampler, kRotationRule, 4);
            const glm::quat q = s.rotation(time);
            if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) ||
                !std::isfinite(q.w))
                nonFinite(s);
            pose.rotation = q;
        } else if (ch.target_path == "weights") {
            const std::size_t targets =
                node.mesh >= 0 && static_cast<std::size_t>(node.mesh) < meshes.defaultWeights.size()
                    ? meshes.defaultWeights[static_cast<std::size_t>(node.mesh)].size()
                    : 0;
            if (targets == 0)
                ctx.fail(field + ".target",
                         fmt::format("animates the weights of nodes[{}], whose mesh has no morph "
                                     "targets",
                                     ch.target_node));
            const SamplerEvaluator s(ctx, model, animation, ch.sampler, kWeightsRule, targets);
            pose.weights = s.evaluate(time);
            if (!finiteVec(pose.weights)) nonFinite(s);
        } else {
            ctx.fail(
                field + ".target.path",
                fmt::format("'{}' is not translation, rotation, scale or weights", ch.target_path));
        }
    }
}

}  // namespace gabortrace::gltf
