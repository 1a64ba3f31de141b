#include "output_files.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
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

void writeTextAtomic(const fs::path& path, const std::string& text) {
    fs::path tmp = path;
    tmp.replace_filename("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.close();
        if (!out) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw std::runtime_error(path.string() + ": cannot write");
        }
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw std::runtime_error(path.string() + ": cannot move temporary file into place");
    }
}

void OutputSet::removeAll() {
    for (const fs::path& w : written_) {
        std::error_code ec;
        fs::remove(w, ec);
    }
    written_.clear();
}

std::string cpuName() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon == std::string::npos) continue;
            const auto start = line.find_first_not_of(' ', colon + 1);
            if (start != std::string::npos) return line.substr(start);
        }
    }
    return "unknown";
}

}  // namespace gabortrace::cli
