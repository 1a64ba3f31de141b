// What the subcommands share about their command line: the line itself, kept for output
// metadata (EXR headers record it so an image says how it was made; main() records it once
// before parsing), and the one parser of --seed, so every command reads a seed alike.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace gabortrace::cli {

void recordCommandLine(int argc, const char* const* argv);

// The recorded arguments joined by spaces, each quoted for a POSIX shell when it needs it,
// so the line can be pasted back into a terminal.
const std::string& recordedCommandLine();

// Adds --seed to `sub`, bound to `seed` (default shown in --help). A seed is a decimal whole
// number with leading zeros ignored: CLI11 on its own reads 010 as octal 8, 0x10 as hex and,
// into a 64-bit seed, -1 as 2^64 - 1. Anything else is refused with one line naming --seed.
CLI::Option* addSeedOption(CLI::App& sub, std::uint32_t& seed, const std::string& description);
CLI::Option* addSeedOption(CLI::App& sub, std::uint64_t& seed, const std::string& description);

}  // namespace gabortrace::cli
