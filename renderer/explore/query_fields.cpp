#include "explore/query_fields.h"

#include <algorithm>
#include <charconv>
#include <limits>

#include <fmt/core.h>

namespace gabortrace::explore {
namespace {

[[noreturn]] void badField(const std::string& message) {
    throw RequestError(message);
}

// The whole of `s` as a double (from_chars: no locale, no leading '+' or spaces accepted).
std::optional<double> parseDouble(std::string_view s) {
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
    return v;
}

}  // namespace

QueryFields::QueryFields(const QueryParams& params, std::initializer_list<std::string_view> known)
    : params_(params) {
    for (auto it = params.begin(); it != params.end(); it = params.upper_bound(it->first)) {
        if (std::find(known.begin(), known.end(), it->first) == known.end()) {
            std::string list;
            for (std::string_view k : known)
                list += (list.empty() ? "" : ", ") + std::string(k);
            badField(fmt::format("{}: unknown field (this endpoint reads {})", it->first, list));
        }
        if (params.count(it->first) > 1) badField(it->first + ": given more than once");
    }
}

bool QueryFields::has(std::string_view name) const {
    return params_.find(std::string(name)) != params_.end();
}

std::optional<std::string> QueryFields::text(std::string_view name) const {
    const auto it = params_.find(std::string(name));
    if (it == params_.end()) return std::nullopt;
    return it->second;
}

std::optional<double> QueryFields::number(std::string_view name) const {
    const auto s = text(name);
    if (!s) return std::nullopt;
    const auto v = parseDouble(*s);
    if (!v) badField(fmt::format("{} = '{}': not a number", name, *s));
    return v;
}

std::optional<int> QueryFields::integer(std::string_view name) const {
    const auto s = text(name);
    if (!s) return std::nullopt;
    long long v = 0;
    const auto [end, ec] = std::from_chars(s->data(), s->data() + s->size(), v);
    if (ec != std::errc() || end != s->data() + s->size() || s->empty() ||
        v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
        badField(fmt::format("{} = '{}': not a whole number", name, *s));
    }
    return static_cast<int>(v);
}

std::optional<std::uint32_t> QueryFields::seed(std::string_view name) const {
    const auto s = text(name);
    if (!s) return std::nullopt;
    std::uint64_t v = 0;
    const bool digits =
        !s->empty() && s->size() <= 20 &&
        std::all_of(s->begin(), s->end(), [](char c) { return c >= '0' && c <= '9'; });
    const auto [end, ec] = std::from_chars(s->data(), s->data() + s->size(), v);
    if (!digits || ec != std::errc() || end != s->data() + s->size() || v > 4294967295ull) {
        badField(
            fmt::format("{} = '{}': must be a decimal whole number in [0, 4294967295]", name, *s));
    }
    return static_cast<std::uint32_t>(v);
}

std::optional<std::array<double, 2>> QueryFields::pair(std::string_view name) const {
    const auto s = text(name);
    if (!s) return std::nullopt;
    const auto comma = s->find(',');
    const auto lo = comma == std::string::npos ? std::nullopt
                                               : parseDouble(std::string_view(*s).substr(0, comma));
    const auto hi = comma == std::string::npos
                        ? std::nullopt
                        : parseDouble(std::string_view(*s).substr(comma + 1));
    if (!lo || !hi) badField(fmt::format("{} = '{}': expected two numbers MIN,MAX", name, *s));
    return std::array<double, 2>{*lo, *hi};
}

NoiseFields noiseFieldsFrom(const QueryFields& q) {
    NoiseFields f;
    f.type = q.text("type");
    f.K = q.number("K");
    f.a = q.number("a");
    f.F0 = q.number("F0");
    f.w0 = q.number("w0");
    f.F0Range = q.pair("F0-range");
    f.w0Range = q.pair("w0-range");
    f.impulses = q.integer("impulses");
    f.seed = q.seed("seed");
    f.seeding = q.text("seeding");
    f.window = q.text("window");
    return f;
}

}  // namespace gabortrace::explore
