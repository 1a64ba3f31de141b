// Where /api/save may write: only a plain file name inside the folder named on the command
// line (--save-dir). No separators, no "..", no hidden names, no following a symlink out.
#pragma once

#include <filesystem>
#include <string>

namespace gabortrace::explore {

// folder / name when `name` is 1..64 characters of letters, digits, '.', '-', '_', starts with
// a letter or digit, ends in ".json", and folder / name is not a symlink or anything but a
// regular file; throws RequestError naming the field "name" otherwise.
std::filesystem::path confinedSavePath(const std::filesystem::path& folder,
                                       const std::string& name);

// Writes `text` there atomically (beside the target, then renamed).
void writeSavedFile(const std::filesystem::path& path, const std::string& text);

}  // namespace gabortrace::explore
