// Reading the query string of an explorer API request (name=value pairs): every value parsed
// whole, with one-line errors naming the field, and unknown or repeated fields refused, so a
// typo in a script gets a 400 rather than a silently different image.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "output/noise_request.h"

namespace gabortrace::explore {

// The parameters of a request as httplib hands them over (a multimap: a name may repeat).
using QueryParams = std::multimap<std::string, std::string>;

// A bad request: the message names the field. The server answers it with HTTP 400.
struct RequestError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class QueryFields {
public:
    // Throws RequestError for a field outside `known` or one given twice.
    QueryFields(const QueryParams& params, std::initializer_list<std::string_view> known);

    bool has(std::string_view name) const;
    std::optional<std::string> text(std::string_view name) const;
    std::optional<double> number(std::string_view name) const;  // "nan"/"inf" parse, as on the CLI
    std::optional<int> integer(std::string_view name) const;
    std::optional<std::uint32_t> seed(std::string_view name) const;  // decimal, 0..2^32-1
    // "min,max"
    std::optional<std::array<double, 2>> pair(std::string_view name) const;

private:
    const QueryParams& params_;
};

// The noise fields of a request: type, K, a, F0, w0, F0-range, w0-range, impulses, seed,
// seeding, window (named as the flags of `gabortrace noise`, without the dashes).
NoiseFields noiseFieldsFrom(const QueryFields& q);

}  // namespace gabortrace::explore
