#include "command_line.h"

#include <algorithm>
#include <string_view>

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

}  // namespace

void recordCommandLine(int argc, const char* const* argv) {
    std::string& line = storage();
    line.clear();
    for (int k = 0; k < argc; ++k) {
        if (k > 0) line += ' ';
        line += shellQuote(argv[k]);
    }
}

const std::string& recordedCommandLine() { return storage(); }

}  // namespace gabortrace::cli
