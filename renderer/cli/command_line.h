// The command line a subcommand was started with, kept for output metadata (EXR headers
// record it so an image says how it was made). main() records it once before parsing.
#pragma once

#include <string>

namespace gabortrace::cli {

void recordCommandLine(int argc, const char* const* argv);

// The recorded arguments joined by spaces, each quoted for a POSIX shell when it needs it,
// so the line can be pasted back into a terminal.
const std::string& recordedCommandLine();

}  // namespace gabortrace::cli
