// Output bookkeeping shared by the subcommands that write several files: probing destinations
// before any work, each failure named by its flag, and removing the folders the probe made when
// the run fails. Atomic text files and sets of outputs are output/atomic_outputs.h.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gabortrace::cli {

// Output folders created while probing, removed (when still empty) if the run fails.
class FolderGuard {
public:
    // Checks that `p` can be written (creating its folder); throws "<flag>: <why>".
    void probe(const std::string& flag, const std::filesystem::path& p);
    void removeMade();

private:
    std::vector<std::filesystem::path> made_;
};

}  // namespace gabortrace::cli
