// Output bookkeeping shared by the subcommands that write several files: probing destinations
// before any work (and removing the folders the probe made when the run fails), atomic text
// files, a set of written files removed together on failure, and the machine's description.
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

// Written beside its target and renamed into place, like writeImageAtomic's images.
void writeTextAtomic(const std::filesystem::path& path, const std::string& text);

// Files written one by one; if a later one fails, removeAll() takes the earlier ones away,
// so a failed run leaves no output at all.
class OutputSet {
public:
    template <class Writer>
    void write(const std::filesystem::path& path, Writer&& writer) {
        try {
            writer();
            written_.push_back(path);
        } catch (...) {
            removeAll();
            throw;
        }
    }
    void removeAll();
    const std::vector<std::filesystem::path>& written() const { return written_; }

private:
    std::vector<std::filesystem::path> written_;
};

// The processor's name as /proc/cpuinfo gives it ("unknown" when it cannot be read).
std::string cpuName();

}  // namespace gabortrace::cli
