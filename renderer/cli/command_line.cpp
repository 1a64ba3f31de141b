#include "command_line.h"

#include <algorithm>
#include <limits>
#include <string_view>
#include <utility>

#include <fmt/core.h>

namespace gabortrace::cli {
namespace {

std::string& storage() {
    static std::string line;
    return line;
}

bool needsQuotes(std::string_view arg) {
    if (arg.empty()) return true;
    return !std::all_of(arg.begin(), arg.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               std::string_view("-_.,:/=+@%").find(c) != std::string_view::npos;
    });
}

std::string shellQuote(std::string_view arg) {
    if (!needsQuotes(arg)) return std::string(arg);
    std::string q = "'";
    for (char c : arg) {
        if (c == '\'') {
            q += "'\\''";
        } else {
            q += c;
        }
    }
    return q + "'";
}

// Rewrites a seed to its plain decimal form (no leading zeros), which CLI11's conversion then
// reads as decimal; returns an error message for anything that is not a decimal number <= max.
std::string canonicalSeed(std::string& value, std::uint64_t max) {
    const auto isDigit = [](char c) { return c >= '0' && c <= '9'; };
    if (value.empty() || !std::all_of(value.begin(), value.end(), isDigit)) {
        return fmt::format("'{}' is not a decimal whole number in [0, {}]", value, max);
    }
    const std::size_t first = std::min(value.find_first_not_of('0'), value.size() - 1);
    std::string digits = value.substr(first);
    std::uint64_t v = 0;
    for (char c : digits) {
        const auto d = static_cast<std::uint64_t>(c - '0');
        if (v > (max - d) / 10) return fmt::format("{} is out of range [0, {}]", value, max);
        v = v * 10 + d;
    }
    value = std::move(digits);
    return {};
}

template <class Seed>
CLI::Option* addSeed(CLI::App& sub, Seed& seed, const std::string& description) {
    constexpr std::uint64_t kMax = std::numeric_limits<Seed>::max();
    // An empty description keeps --help's type name as CLI11 prints it (UINT).
    const CLI::Validator decimal([](std::string& value) { return canonicalSeed(value, kMax); }, "",
                                 "decimal seed");
    return sub.add_option("--seed", seed, description)->transform(decimal)->capture_default_str();
}

}  // namespace

void recordCommandLine(int argc, const char* const* argv) {
    std::string& line = storage();
    line.clear();
    for (int k = 0; k < argc; ++k) {
        if (k > 0) line += ' ';
        line += shellQuote(argv[k]);
    }
}

const std::string& recordedCommandLine() {
    return storage();
}

CLI::Option* addSeedOption(CLI::App& sub, std::uint32_t& seed, const std::string& description) {
    return addSeed(sub, seed, description);
}

CLI::Option* addSeedOption(CLI::App& sub, std::uint64_t& seed, const std::string& description) {
    return addSeed(sub, seed, description);
}

}  // namespace gabortrace::cli
