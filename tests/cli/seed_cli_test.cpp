// --seed as every command that takes it reads it: a decimal whole number, leading zeros ignored
// (CLI11 on its own reads 010 as octal 8), and anything else (hex, a sign, a fraction, a value
// beyond the seed's range: 32 bits for the noise, 64 for render's sampler) refused with one line
// naming --seed, writing nothing.
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

using Args = std::vector<std::string>;

// A small run of `command` (noise, plane or render) with `seed`, writing out.exr in its folder
// (render adds its out.png preview).
Args seedArgs(const std::string& command, const std::string& seed) {
    if (command == "noise") {
        return {"noise", "--res", "16",      "--scale",      "0.25", "--seed",
                seed,    "-o",    "out.exr", "--no-preview", "-q"};
    }
    if (command == "plane") {
        return {"plane", "--res", "24",      "16",           "--seed",
                seed,    "-o",    "out.exr", "--no-preview", "--quiet"};
    }
    return {"render", "--res", "16", "12", "--spp", "1", "--seed", seed, "-o", "out.exr", "-q"};
}

ReadImage runWithSeed(const std::string& command, const std::string& seed) {
    ScratchFolder dir("seed_" + command);
    const RunResult r = runGabortrace(seedArgs(command, seed), dir.path());
    EXPECT_EQ(r.exitCode, 0) << command << " --seed " << seed << ": " << r.err;
    return readImage(dir / "out.exr");
}

// The seed the image's header says it was made with.
std::string recordedSeed(const std::string& command, const ReadImage& img) {
    if (command == "render") return std::string(img.spec.get_string_attribute("gabortrace:seed"));
    // noise and plane record the noise flags; " --seed N " holds the seed.
    const std::string flags(img.spec.get_string_attribute("gabor:parameters"));
    const std::size_t at = flags.find(" --seed ");
    if (at == std::string::npos) return "(no --seed in '" + flags + "')";
    const std::size_t from = at + 8;
    return flags.substr(from, flags.find(' ', from) - from);
}

const char* const kCommands[] = {"noise", "plane", "render"};

TEST(SeedCli, LeadingZerosAreIgnoredNotOctal) {
    for (const std::string command : kCommands) {
        const ReadImage padded = runWithSeed(command, "010");
        const ReadImage ten = runWithSeed(command, "10");
        const ReadImage eight = runWithSeed(command, "8");
        EXPECT_EQ(padded.pixels, ten.pixels) << command;
        EXPECT_NE(padded.pixels, eight.pixels) << command;
        EXPECT_EQ(recordedSeed(command, padded), "10") << command;
    }
    EXPECT_EQ(recordedSeed("noise", runWithSeed("noise", "000")), "0");
    EXPECT_EQ(recordedSeed("noise", runWithSeed("noise", "004294967295")), "4294967295");
    EXPECT_EQ(recordedSeed("render", runWithSeed("render", "018446744073709551615")),
              "18446744073709551615");
}

// Every refusal comes from the one parser the commands share: noise gets every kind of bad
// value, plane (whose flags come from the same registration as noise's) and render (a 64-bit
// seed) one per kind of mistake and their own range.
TEST(SeedCli, AnythingButADecimalSeedIsRefused) {
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"noise",
         {"0x10", "-1", "+5", "1.5", "", "4294967296", "0004294967296", "18446744073709551616"}},
        {"plane", {"0x10", "4294967296"}},
        {"render", {"-1", "0x10", "18446744073709551616"}},
    };
    for (const auto& [command, seeds] : cases) {
        for (const std::string& seed : seeds) {
            ScratchFolder dir("seed_bad");
            const RunResult r = runGabortrace(seedArgs(command, seed), dir.path());
            EXPECT_NE(r.exitCode, 0) << command << " --seed '" << seed << "'";
            EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
            EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
            EXPECT_TRUE(dir.entries().empty()) << command << " --seed '" << seed << "'";
        }
    }
}

}  // namespace
}  // namespace gabortrace::test
