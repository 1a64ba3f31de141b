#include "output/part_merge.h"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

#include "output/part_file.h"

namespace gabortrace {

namespace fs = std::filesystem;

namespace {

std::string rectText(const PixelRect& r) {
    return std::to_string(r.x0) + " " + std::to_string(r.y0) + " " + std::to_string(r.x1) + " " +
           std::to_string(r.y1);
}

struct Job {
    int width = 0, height = 0, spp = 0;
    PixelRect crop;
};

Job jobOf(const PartHeader& p) {
    Job job;
    const std::string res = entryText(p.metadata, "gabortrace:resolution");
    char tail = 0;
    if (std::sscanf(res.c_str(), "%dx%d%c", &job.width, &job.height, &tail) != 2 ||
        job.width != p.fullWidth || job.height != p.fullHeight)
        refusePart(p.path, "gabortrace:resolution",
                   "'" + res + "' does not match the display window");
    const std::string crop = entryText(p.metadata, "gabortrace:crop");
    PixelRect& c = job.crop;
    if (std::sscanf(crop.c_str(), "%d %d %d %d%c", &c.x0, &c.y0, &c.x1, &c.y1, &tail) != 4 ||
        c.empty() || c.x0 < 0 || c.y0 < 0 || c.x1 > job.width || c.y1 > job.height)
        refusePart(p.path, "gabortrace:crop", "'" + crop + "' is not a rectangle of the image");
    const Metadata::Entry* spp = findEntry(p.metadata, "gabortrace:spp");
    if (!spp || spp->kind != Metadata::Entry::Kind::Int || spp->i < 1)
        refusePart(p.path, "gabortrace:spp", "missing or not a positive integer");
    job.spp = static_cast<int>(spp->i);
    return job;
}

// Every pixel of the job's crop must get each sample index of [0, spp) from exactly one part.
// Checked over the cells that the parts' tile edges cut the crop into: within a cell every
// pixel is covered by the same parts.
void checkCoverage(const std::vector<PartHeader>& parts, const Job& job) {
    std::set<int> xs = {job.crop.x0, job.crop.x1}, ys = {job.crop.y0, job.crop.y1};
    for (const PartHeader& p : parts) {
        xs.insert(p.tile.x0);
        xs.insert(p.tile.x1);
        ys.insert(p.tile.y0);
        ys.insert(p.tile.y1);
    }
    const std::vector<int> xv(xs.begin(), xs.end()), yv(ys.begin(), ys.end());
    std::vector<const PartHeader*> covering;
    for (std::size_t j = 0; j + 1 < yv.size(); ++j) {
        for (std::size_t i = 0; i + 1 < xv.size(); ++i) {
            const PixelRect cell{xv[i], yv[j], xv[i + 1], yv[j + 1]};
            covering.clear();
            for (const PartHeader& p : parts) {
                if (p.tile.x0 <= cell.x0 && cell.x1 <= p.tile.x1 && p.tile.y0 <= cell.y0 &&
                    cell.y1 <= p.tile.y1)
                    covering.push_back(&p);
            }
            std::sort(covering.begin(), covering.end(),
                      [](const PartHeader* a, const PartHeader* b) {
                          return a->firstSample < b->firstSample;
                      });
            int next = 0;
            const PartHeader* previous = nullptr;
            for (const PartHeader* p : covering) {
                if (p->firstSample < next) {
                    refusePart(p->path, kSamplesAttribute,
                               "samples " + std::to_string(p->firstSample) + ".." +
                                   std::to_string(p->firstSample + p->sampleCount - 1) +
                                   " of pixels " + rectText(cell) + " overlap those of " +
                                   previous->path.string());
                }
                if (p->firstSample > next) {
                    refusePart(p->path, kSamplesAttribute,
                               "no part has samples " + std::to_string(next) + ".." +
                                   std::to_string(p->firstSample - 1) + " of pixels " +
                                   rectText(cell) + " (a part is missing)");
                }
                next = p->firstSample + p->sampleCount;
                previous = p;
            }
            if (next < job.spp) {
                const std::string what = "no part has samples " + std::to_string(next) + ".." +
                                         std::to_string(job.spp - 1) + " of pixels " +
                                         rectText(cell) + " (a part is missing)";
                if (previous) refusePart(previous->path, kSamplesAttribute, what);
                refusePart(parts.front().path, kTileAttribute, what);
            }
        }
    }
}

}  // namespace

MergedRender mergeParts(const std::vector<fs::path>& paths) {
    if (paths.empty()) throw std::runtime_error("merge: no part files given");
    std::vector<PartHeader> parts;
    for (const fs::path& p : paths)
        parts.push_back(readPartHeader(p));
    const PartHeader& first = parts.front();
    const Job job = jobOf(first);
    for (const PartHeader& p : parts) {
        for (const std::string& field : partJobFields()) {
            const Metadata::Entry* mine = findEntry(p.metadata, field);
            const Metadata::Entry* theirs = findEntry(first.metadata, field);
            const std::string a = entryText(p.metadata, field);
            const std::string b = entryText(first.metadata, field);
            if (!mine != !theirs || a != b) {
                refusePart(p.path, field,
                           "'" + (mine ? a : std::string("(none)")) + "' where " +
                               first.path.string() + " has '" +
                               (theirs ? b : std::string("(none)")) +
                               "' (parts of different jobs)");
            }
        }
        if (p.half != first.half)
            refusePart(p.path, "channel R",
                       std::string(p.half ? "half" : "float") + " where " + first.path.string() +
                           " has " + (first.half ? "half" : "float") +
                           " (parts of different jobs)");
        jobOf(p);  // the display window against the recorded resolution
        if (p.tile.x0 < job.crop.x0 || p.tile.y0 < job.crop.y0 || p.tile.x1 > job.crop.x1 ||
            p.tile.y1 > job.crop.y1)
            refusePart(p.path, kTileAttribute,
                       rectText(p.tile) + " lies outside the job's crop " + rectText(job.crop));
        if (p.firstSample + p.sampleCount > job.spp)
            refusePart(p.path, kSamplesAttribute,
                       std::to_string(p.firstSample) + " " + std::to_string(p.sampleCount) +
                           " goes beyond the job's " + std::to_string(job.spp) + " samples");
    }
    for (std::size_t i = 0; i < parts.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
            std::error_code ec;
            if (fs::equivalent(parts[i].path, parts[j].path, ec))
                refusePart(parts[i].path, "file", "given twice");
        }
    }
    checkCoverage(parts, job);

    MergedRender merged{Film(job.width, job.height, job.crop), {}, first.half};
    double seconds = 0.0;
    long long rays = 0, invalid = 0;
    for (const PartHeader& p : parts) {
        const std::vector<float> state = readPartState(p);
        if (!merged.film.addExactState(p.tile, state))
            refusePart(p.path, "exact layers", "values that are not exact sums (a damaged file)");
        if (const Metadata::Entry* e = findEntry(p.metadata, "gabortrace:renderTime"))
            seconds += e->kind == Metadata::Entry::Kind::Float ? e->f : static_cast<double>(e->i);
        if (const Metadata::Entry* e = findEntry(p.metadata, "gabortrace:rays"))
            rays += e->integer();
        if (const Metadata::Entry* e = findEntry(p.metadata, "gabortrace:invalidSamples"))
            invalid += e->integer();
    }
    for (const Metadata::Entry& e : first.metadata.entries) {
        if (e.name == kPartAttribute || e.name == kTileAttribute || e.name == kSamplesAttribute ||
            e.name == kExactLayersAttribute || e.name == "gabortrace:renderTime" ||
            e.name == "gabortrace:rays" || e.name == "gabortrace:invalidSamples" ||
            e.name == "gabortrace:samplesCompleted" || e.name == "gabortrace:renderId" ||
            e.name == "gabortrace:commandLine")
            continue;
        merged.metadata.entries.push_back(e);
    }
    merged.metadata.set("gabortrace:renderTime", seconds);
    merged.metadata.set("gabortrace:rays", rays);
    merged.metadata.set("gabortrace:invalidSamples", invalid);
    merged.metadata.set("gabortrace:samplesCompleted",
                        static_cast<long long>(merged.film.minSampleCount()));
    return merged;
}

}  // namespace gabortrace
