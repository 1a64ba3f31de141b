#include "output/atomic_outputs.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace gabortrace {

namespace fs = std::filesystem;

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

StagingFolder::StagingFolder(const fs::path& dir, const std::string& prefix)
    : path_(dir / (prefix + std::to_string(::getpid()))) {
    std::error_code ec;
    fs::remove_all(path_, ec);
    fs::create_directories(path_);
}

StagingFolder::~StagingFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
}

void StagingFolder::commit(const fs::path& dir, const std::string& last) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(path_))
        files.push_back(e.path());
    std::stable_partition(files.begin(), files.end(),
                          [&](const fs::path& p) { return p.filename() != last; });
    for (const fs::path& f : files)
        fs::rename(f, dir / f.filename());
}

}  // namespace gabortrace
