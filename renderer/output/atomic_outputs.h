// Writing a run's files so that a failure leaves none of them half done: a text file written
// beside its target and renamed into place (as writeImageAtomic does for images), a set of
// written files removed together when a later one fails, and a staging folder whose files are
// moved into place together at the end, the one that vouches for the others last.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gabortrace {

// Written beside its target and renamed into place. Throws std::runtime_error naming the file.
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

// A hidden folder DIR/<prefix><pid> that a run writes its outputs into; commit() moves them
// into DIR, and the destructor removes whatever is left, so an interrupted or failed run leaves
// DIR as it was (a stored ground truth there stays usable).
class StagingFolder {
public:
    // Creates the folder, emptied first (a crashed run with the same pid may have left one).
    StagingFolder(const std::filesystem::path& dir, const std::string& prefix);
    ~StagingFolder();
    StagingFolder(const StagingFolder&) = delete;
    StagingFolder& operator=(const StagingFolder&) = delete;

    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

    // Moves every staged file into `dir`, the one named `last` after all the others: when it
    // is there (a manifest), so is everything it names.
    void commit(const std::filesystem::path& dir, const std::string& last);

private:
    std::filesystem::path path_;
};

}  // namespace gabortrace
