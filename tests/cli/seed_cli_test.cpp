// --seed as every command that takes it reads it: a decimal whole number, leading zeros ignored
// (CLI11 on its own reads 010 as octal 8), and anything else (hex, a sign, a fraction, a value
// beyond the seed's range) refused with one line naming --seed, writing nothing.
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

using Args = std::vector<std::string>;

// A small run of `command` (noise or plane) with `seed`, writing only out.exr in dir.
Args seedArgs(const std::string& command, const std::string& seed, const std::string& out) {
    if (command == "noise") {
        return {"noise", "--res", "16", "--scale",      "0.25", "--seed",
                seed,    "-o",    out,  "--no-preview", "-q"};
    }
    return {"plane", "--res", "24", "16", "--seed", seed, "-o", out, "--no-preview", "--quiet"};
}

ReadImage runWithSeed(const std::string& command, const std::string& seed) {
    ScratchFolder dir("seed_" + command);
    const RunResult r = runGabortrace(seedArgs(command, seed, "out.exr"), dir.path());
    EXPECT_EQ(r.exitCode, 0) << command << " --seed " << seed << ": " << r.err;
    return readImage(dir / "out.exr");
}

const char* const kCommands[] = {"noise", "plane"};

TEST(SeedCli, LeadingZerosAreIgnoredNotOctal) {
    for (const std::string command : kCommands) {
        const ReadImage padded = runWithSeed(command, "010");
        const ReadImage ten = runWithSeed(command, "10");
        const ReadImage eight = runWithSeed(command, "8");
        EXPECT_EQ(padded.pixels, ten.pixels) << command;
        EXPECT_NE(padded.pixels, eight.pixels) << command;
        // The recorded parameters say 10 too, so the run can be reproduced from them.
        const std::string parameters(padded.spec.get_string_attribute("gabor:parameters"));
        EXPECT_NE(parameters.find("--seed 10 "), std::string::npos)
            << command << ": " << parameters;
    }
    const ReadImage zero = runWithSeed("noise", "000");
    EXPECT_EQ(std::string(zero.spec.get_string_attribute("gabor:seed")), "0");
    const ReadImage largest = runWithSeed("noise", "004294967295");
    EXPECT_EQ(std::string(largest.spec.get_string_attribute("gabor:seed")), "4294967295");
}

// Every refusal comes from the one parser both commands share: noise gets every kind of bad
// value, plane (whose flags come from the same registration) one per kind of mistake.
TEST(SeedCli, AnythingButADecimalSeedIsRefused) {
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"noise",
         {"0x10", "-1", "+5", "1.5", "", "4294967296", "0004294967296", "18446744073709551616"}},
        {"plane", {"0x10", "4294967296"}},
    };
    for (const auto& [command, seeds] : cases) {
        for (const std::string& seed : seeds) {
            ScratchFolder dir("seed_bad");
            const RunResult r = runGabortrace(seedArgs(command, seed, "out.exr"), dir.path());
            EXPECT_NE(r.exitCode, 0) << command << " --seed '" << seed << "'";
            EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
            EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
            EXPECT_TRUE(dir.entries().empty()) << command << " --seed '" << seed << "'";
        }
    }
}

}  // namespace
}  // namespace gabortrace::test
