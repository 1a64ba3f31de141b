#include "output_files.h"

#include <algorithm>
#include <stdexcept>

#include "output/image_output.h"

namespace gabortrace::cli {

namespace fs = std::filesystem;

void FolderGuard::probe(const std::string& flag, const fs::path& p) {
    for (fs::path d = fs::absolute(p).parent_path(); !d.empty() && !fs::exists(d);
         d = d.parent_path()) {
        made_.push_back(d);
    }
    try {
        checkOutputWritable(p);
    } catch (const std::exception& e) {
        removeMade();
        throw std::runtime_error(flag + ": " + e.what());
    }
}

void FolderGuard::removeMade() {
    std::sort(made_.begin(), made_.end());
    for (auto it = made_.rbegin(); it != made_.rend(); ++it) {
        std::error_code ec;
        fs::remove(*it, ec);  // only removes empty folders
    }
    made_.clear();
}

}  // namespace gabortrace::cli
