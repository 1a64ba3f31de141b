#include "explore/save_folder.h"

#include <algorithm>
#include <system_error>

#include "explore/query_fields.h"
#include "output/atomic_outputs.h"

namespace gabortrace::explore {

std::filesystem::path confinedSavePath(const std::filesystem::path& folder,
                                       const std::string& name) {
    auto allowed = [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '.' || c == '-' || c == '_';
    };
    const bool shape =
        !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), allowed) &&
        name.front() != '.' && name.front() != '-' && name.size() > 5 &&
        name.substr(name.size() - 5) == ".json" && name.find("..") == std::string::npos;
    if (!shape) {
        throw RequestError("name = '" + name +
                           "': must be a plain file name ending in .json (letters, digits, '.', "
                           "'-', '_'; no folders)");
    }
    const std::filesystem::path path = folder / name;
    std::error_code ec;
    const auto status = std::filesystem::symlink_status(path, ec);
    if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
        throw RequestError("name = '" + name +
                           "': exists in the save folder and is not a regular file");
    }
    return path;
}

void writeSavedFile(const std::filesystem::path& path, const std::string& text) {
    writeTextAtomic(path, text);
}

}  // namespace gabortrace::explore
