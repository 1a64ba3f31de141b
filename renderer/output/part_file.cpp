#include "output/part_file.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "output/render_output.h"

namespace gabortrace {

namespace fs = std::filesystem;

const std::vector<std::string>& partJobFields() {
    // The version first: another build may render other pixels for the same options.
    static const std::vector<std::string> fields = {"gabortrace:version",
                                                    "gabortrace:sceneHash",
                                                    "gabortrace:overlayHash",
                                                    "gabortrace:environmentHash",
                                                    "gabortrace:resolution",
                                                    "gabortrace:crop",
                                                    "gabortrace:spp",
                                                    "gabortrace:seed",
                                                    "gabortrace:camera",
                                                    "gabortrace:integrator",
                                                    "gabortrace:maxDepth",
                                                    "gabortrace:clampDirect",
                                                    "gabortrace:clampIndirect",
                                                    "gabortrace:sampler",
                                                    "gabortrace:pixelFilter",
                                                    "gabortrace:textureFilter",
                                                    "gabortrace:textureFootprint",
                                                    "gabortrace:animation",
                                                    "gabortrace:time",
                                                    "gabortrace:variant"};
    return fields;
}

const Metadata::Entry* findEntry(const Metadata& metadata, std::string_view name) {
    for (const Metadata::Entry& e : metadata.entries) {
        if (e.name == name) return &e;
    }
    return nullptr;
}

std::string entryText(const Metadata& metadata, std::string_view name) {
    const Metadata::Entry* e = findEntry(metadata, name);
    if (!e) return "";
    switch (e->kind) {
        case Metadata::Entry::Kind::String:
            return e->s;
        case Metadata::Entry::Kind::Int:
            return std::to_string(e->i);
        case Metadata::Entry::Kind::Float: {
            char text[32];
            std::snprintf(text, sizeof text, "%.9g", e->f);
            return text;
        }
    }
    return "";
}

StagedFile stagePartExr(const fs::path& path, const Film& film, bool half,
                        const Metadata& metadata) {
    ImageSpecOut spec = renderExrSpec(film, half, metadata);
    const std::vector<float> layers = renderExrPixels(film, spec);
    const std::vector<float> exact = film.exactState();
    const std::vector<std::string>& exactNames = Film::exactChannelNames();
    const std::size_t nl = spec.channels.size(), ne = exactNames.size();
    if (spec.channelTypes.empty()) spec.channelTypes.assign(nl, spec.type);
    spec.channels.insert(spec.channels.end(), exactNames.begin(), exactNames.end());
    spec.channelTypes.insert(spec.channelTypes.end(), ne, PixelType::Float);
    const std::size_t pixels = layers.size() / nl;
    std::vector<float> all(pixels * (nl + ne));
    for (std::size_t i = 0; i < pixels; ++i) {
        std::copy_n(&layers[i * nl], nl, &all[i * (nl + ne)]);
        std::copy_n(&exact[i * ne], ne, &all[i * (nl + ne) + nl]);
    }
    return stageImage(path, spec, all);
}

void refusePart(const fs::path& path, std::string_view field, const std::string& why) {
    throw std::runtime_error(path.string() + ": " + std::string(field) + ": " + why);
}

namespace {

// OIIO's messages may span lines; the command's errors are one line.
std::string oneLine(std::string text) {
    std::replace(text.begin(), text.end(), '\n', ' ');
    while (!text.empty() && text.back() == ' ')
        text.pop_back();
    return text;
}

std::unique_ptr<OIIO::ImageInput> openPart(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) refusePart(path, "file", "no such file");
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) refusePart(path, "file", "not a readable EXR (" + oneLine(OIIO::geterror()) + ")");
    if (std::string(in->format_name()) != "openexr")
        refusePart(path, "file", std::string("not an EXR (") + in->format_name() + ")");
    return in;
}

bool parseInts(const std::string& text, int* values, int n) {
    int used = 0;
    for (int k = 0; k < n; ++k) {
        int consumed = 0;
        if (std::sscanf(text.c_str() + used, " %d%n", &values[k], &consumed) != 1) return false;
        used += consumed;
    }
    return text.find_first_not_of(' ', static_cast<std::size_t>(used)) == std::string::npos;
}

}  // namespace

PartHeader readPartHeader(const fs::path& path) {
    auto in = openPart(path);
    const OIIO::ImageSpec& spec = in->spec();
    PartHeader part;
    part.path = path;
    for (const OIIO::ParamValue& p : spec.extra_attribs) {
        const std::string name = p.name().string();
        if (!name.starts_with("gabortrace:") && name != "Software") continue;
        if (p.type() == OIIO::TypeString) {
            part.metadata.set(name, std::string(p.get_string()));
        } else if (p.type() == OIIO::TypeInt) {
            part.metadata.set(name, static_cast<long long>(p.get_int()));
        } else if (p.type() == OIIO::TypeFloat) {
            part.metadata.set(name, static_cast<double>(p.get_float()));
        } else if (p.type() == OIIO::TypeDesc::DOUBLE) {
            part.metadata.set(name, *static_cast<const double*>(p.data()));
        }
    }
    if (spec.get_int_attribute(std::string(kPartAttribute), 0) != 1) {
        refusePart(path, std::string(kPartAttribute),
                   "missing (not a gabortrace part file: render it with --part)");
    }
    part.tile = {spec.x, spec.y, spec.x + spec.width, spec.y + spec.height};
    part.fullWidth = spec.full_width;
    part.fullHeight = spec.full_height;
    int t[4];
    const std::string tileText = entryText(part.metadata, kTileAttribute);
    if (!parseInts(tileText, t, 4) || t[0] != part.tile.x0 || t[1] != part.tile.y0 ||
        t[2] != part.tile.x1 || t[3] != part.tile.y1) {
        refusePart(path, std::string(kTileAttribute),
                   "'" + tileText + "' does not match the data window");
    }
    int s[2];
    const std::string samplesText = entryText(part.metadata, kSamplesAttribute);
    if (!parseInts(samplesText, s, 2) || s[0] < 0 || s[1] < 1) {
        refusePart(path, std::string(kSamplesAttribute),
                   "'" + samplesText + "' is not FIRST COUNT (COUNT >= 1)");
    }
    part.firstSample = s[0];
    part.sampleCount = s[1];
    if (spec.get_int_attribute("gabortrace:partial", 0) != 0) {
        refusePart(path, "gabortrace:partial", "1 (the render of this part was interrupted)");
    }
    for (const std::string& name : Film::exactChannelNames()) {
        const auto it = std::find(spec.channelnames.begin(), spec.channelnames.end(), name);
        if (it == spec.channelnames.end()) refusePart(path, "channel " + name, "missing");
        if (spec.channelformat(static_cast<int>(it - spec.channelnames.begin())) !=
            OIIO::TypeDesc::FLOAT)
            refusePart(path, "channel " + name, "not float");
    }
    const auto r = std::find(spec.channelnames.begin(), spec.channelnames.end(), "R");
    if (r == spec.channelnames.end()) refusePart(path, "channel R", "missing");
    part.half =
        spec.channelformat(static_cast<int>(r - spec.channelnames.begin())) == OIIO::TypeDesc::HALF;
    return part;
}

std::vector<float> readPartState(const PartHeader& part) {
    auto in = openPart(part.path);
    const OIIO::ImageSpec& spec = in->spec();
    const std::size_t pixels = static_cast<std::size_t>(spec.width) * spec.height;
    std::vector<float> all(pixels * static_cast<std::size_t>(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()))
        refusePart(part.path, "pixels", "unreadable, truncated? (" + oneLine(in->geterror()) + ")");
    const std::vector<std::string>& names = Film::exactChannelNames();
    std::vector<std::size_t> index;
    for (const std::string& name : names)
        index.push_back(static_cast<std::size_t>(
            std::find(spec.channelnames.begin(), spec.channelnames.end(), name) -
            spec.channelnames.begin()));
    std::vector<float> state(pixels * names.size());
    for (std::size_t i = 0; i < pixels; ++i) {
        for (std::size_t c = 0; c < names.size(); ++c)
            state[i * names.size() + c] = all[i * spec.nchannels + index[c]];
    }
    return state;
}

}  // namespace gabortrace
