// `gabortrace merge PARTS... -o OUT.exr`: the render a farm split into part files (tiles and
// sample ranges, `render --part`) put back together, bit for bit the single render with the
// same options, as an EXR and its PNG preview like `render` writes. Nothing is written unless
// every part checks out; the output is staged and renamed into place and may not be a part.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/core.h>

#include "command_line.h"
#include "commands.h"
#include "output/part_merge.h"
#include "output/render_output.h"
#include "output_files.h"
#include "scene_setup.h"

namespace gabortrace::cli {
namespace {

namespace fs = std::filesystem;

struct MergeOptions {
    std::vector<std::string> parts;
    std::string output;
    bool quiet = false;
};

bool sameFile(const fs::path& a, const fs::path& b) {
    std::error_code ec;
    if (fs::equivalent(a, b, ec)) return true;
    return fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal();
}

int runMerge(const MergeOptions& o) {
    const fs::path exrPath = o.output;
    std::string extension = exrPath.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".exr")
        fail("-o " + o.output +
             ": the output must be an .exr file (a .png preview is written "
             "beside it)");
    const fs::path pngPath = previewPathFor(exrPath);
    std::vector<fs::path> parts(o.parts.begin(), o.parts.end());
    for (const fs::path& p : parts) {
        if (sameFile(p, exrPath) || sameFile(p, pngPath))
            fail("-o " + o.output + ": would overwrite the part " + p.string());
    }
    MergedRender merged = mergeParts(parts);
    merged.metadata.set("gabortrace:commandLine", recordedCommandLine());
    FolderGuard folders;
    folders.probe("-o", exrPath);
    folders.probe("-o (preview)", pngPath);
    try {
        writeRenderPair(exrPath, pngPath, merged.film, merged.half, merged.metadata);
    } catch (...) {
        folders.removeMade();
        throw;
    }
    if (!o.quiet) {
        fmt::print(stderr, "gabortrace: merged {} parts into {} and {}\n", parts.size(),
                   exrPath.string(), pngPath.string());
    }
    return 0;
}

}  // namespace

Runner registerMergeCommand(CLI::App& app) {
    auto o = std::make_shared<MergeOptions>();
    CLI::App* sub = app.add_subcommand(
        "merge", "put part files (render --part: tiles, sample ranges) back into one render");
    sub->add_option("parts", o->parts, "the part EXRs of one job")->required();
    sub->add_option("-o,--output", o->output, "output .exr (the .png preview goes beside it)")
        ->required();
    sub->add_flag("-q,--quiet", o->quiet, "no summary on stderr");
    return [o] { return runMerge(*o); };
}

}  // namespace gabortrace::cli
