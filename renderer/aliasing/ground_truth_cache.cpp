#include "aliasing/ground_truth_cache.h"

#include <utility>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "aliasing/content_hash.h"

namespace gabortrace {

namespace fs = std::filesystem;
using nlohmann::json;

json groundTruthKey(const GroundTruthInputs& in) {
    const std::string overlayAbs =
        in.overlay.empty() ? "" : fs::absolute(in.overlay).lexically_normal().string();
    return {{"scene", fs::absolute(in.scene).lexically_normal().string()},
            {"scene_hash", sceneContentHash(in.scene)},
            {"overlay", overlayAbs},
            {"overlay_hash", in.overlay.empty() ? "" : fileContentHash(in.overlay)},
            {"environment", in.environment},
            {"environment_hash",
             fs::is_regular_file(in.environment) ? fileContentHash(in.environment) : ""},
            {"camera", in.camera},
            {"resolution", {in.width, in.height}},
            {"gt_spp", in.spp},
            // A string: JSON readers need not hold a 64-bit integer exactly.
            {"seed", std::to_string(in.seed)},
            {"integrator", in.integrator},
            {"max_depth", in.maxDepth},
            {"sampler", in.sampler},
            {"software", GABORTRACE_VERSION}};
}

StoredGroundTruth readStoredGroundTruth(const fs::path& dir, const std::string& key, int w, int h) {
    const fs::path exr = dir / "gt.exr", png = dir / "gt.png";
    if (!fs::is_regular_file(exr) || !fs::is_regular_file(png)) return {{}, "none in the folder"};
    auto in = OIIO::ImageInput::open(exr.string());
    if (!in) return {{}, "gt.exr unreadable"};
    const OIIO::ImageSpec spec = in->spec();
    if (spec.get_string_attribute(kGroundTruthKeyAttribute) != key)
        return {{}, "its inputs differ"};
    if (spec.width != w || spec.height != h || spec.x != 0 || spec.y != 0)
        return {{}, "its size differs"};
    std::vector<float> all(static_cast<std::size_t>(w) * h * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()))
        return {{}, "gt.exr unreadable"};
    CompareImage gt{"gt", "ground_truth", spec.get_int_attribute("gabortrace:spp", 0),
                    spec.get_float_attribute("gabortrace:renderTime", 0.0f)};
    keepLayers(gt, all, spec.channelnames);
    if (gt.rgb.empty() || gt.alpha.empty() || gt.normal.empty())
        return {{}, "gt.exr lacks R, G, B, A or N"};
    gt.reused = true;
    return {std::move(gt), ""};
}

}  // namespace gabortrace
