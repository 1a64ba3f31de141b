// libFuzzer target: `gabortrace noise` with the words of the input as its arguments (split at
// white space), parsed and run by the command itself in this process's private folder. Two
// edits keep every run cheap and inside that folder: a word holding '/' is dropped (outputs
// are then relative to the folder), and the image is always 4 x 4 (--res and its values are
// dropped and "--res 4 4" is added). A refusal must be one line; a run must not crash.
#include <unistd.h>

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "fuzz_support.h"

namespace {

using namespace gabortrace;

bool allDigits(std::string_view s) {
    if (s.empty()) return false;
    for (char c : s)
        if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    return true;
}

std::vector<std::string> arguments(std::string_view text) {
    std::vector<std::string> words;
    std::string word;
    for (char c : text) {
        if (std::isspace(static_cast<unsigned char>(c)) || c == '\0') {
            if (!word.empty()) words.push_back(std::move(word));
            word.clear();
        } else {
            word += c;
        }
    }
    if (!word.empty()) words.push_back(std::move(word));

    std::vector<std::string> kept{"gabortrace", "noise"};
    for (std::size_t i = 0; i < words.size(); ++i) {
        const std::string& w = words[i];
        if (w.find('/') != std::string::npos || w.rfind("--res=", 0) == 0) continue;
        if (w == "--res") {
            for (int k = 0; k < 2 && i + 1 < words.size() && allDigits(words[i + 1]); ++k)
                ++i;
            continue;
        }
        kept.push_back(w);
    }
    for (const char* w : {"--res", "4", "4", "--quiet"})
        kept.emplace_back(w);
    return kept;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // Relative outputs land in the private folder.
    if (chdir(fuzz::privateFolder().c_str()) != 0) fuzz::finding("cannot enter the folder");
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::string> words =
        arguments(std::string_view(reinterpret_cast<const char*>(data), size));
    std::vector<const char*> argv;
    for (const std::string& w : words)
        argv.push_back(w.c_str());

    CLI::App app{"gabortrace"};
    app.require_subcommand(1);
    const cli::Runner run = cli::registerNoiseCommand(app);
    try {
        app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ParseError& e) {
        fuzz::checkRefusal(e);
        return 0;
    }
    try {
        run();
    } catch (const std::exception& e) {
        fuzz::checkRefusal(e);
    }
    return 0;
}
