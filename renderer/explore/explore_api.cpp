#include "explore/explore_api.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <system_error>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "explore/png_memory.h"
#include "explore/save_folder.h"
#include "explore/view_request.h"
#include "explore/web_assets.h"
#include "gabor/filter.h"
#include "gabor/gradient_statistics.h"
#include "gabor/noise.h"
#include "gabor/statistics.h"
#include "output/noise_image.h"
#include "texture/color_ramp.h"

namespace gabortrace::explore {
namespace {

using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

// How long a preview request waits for its frame before answering 504 (the first frame of a
// small scene takes well under a second; a big one may not).
constexpr auto kPreviewWait = std::chrono::seconds(20);

ApiResponse jsonResponse(const Json& body) {
    ApiResponse r;
    r.body = body.dump(2);
    return r;
}

ApiResponse supersededResponse(const std::string& channel) {
    return errorResponse(409, "superseded by a newer request on channel '" + channel + "'");
}

ApiResponse pngResponse(const DisplayImage& image) {
    ApiResponse r;
    r.contentType = "image/png";
    r.body = encodePng(image);
    return r;
}

double millisecondsSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string hexColour(const glm::vec3& c) {
    auto byte = [](float v) {
        return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255));
    };
    return fmt::format("#{:02x}{:02x}{:02x}", byte(c.r), byte(c.g), byte(c.b));
}

}  // namespace

std::shared_ptr<const NoiseRaster> ExploreApi::raster(const ViewRequest& r,
                                                      const NoiseViewport& view,
                                                      const RequestGate::Ticket& ticket) {
    const std::string key = RasterCache::key(r.params, r.image.width, r.image.height, view);
    const auto stale = [&] { return ticket.stale(); };
    bool claimed = false;
    if (auto cached = cache_.acquire(key, stale, claimed)) return cached;
    if (!claimed) return nullptr;  // stale while another request rendered it
    std::optional<NoiseRaster> fresh;
    try {
        const gabor::GaborNoise noise(r.params);
        fresh = renderNoiseView(noise, r.image.width, r.image.height, view, stale);
    } catch (...) {
        cache_.abandon(key);  // or a request waiting for it would wait until superseded
        throw;
    }
    if (!fresh) {
        cache_.abandon(key);
        return nullptr;
    }
    auto shared = std::make_shared<const NoiseRaster>(std::move(*fresh));
    cache_.insert(key, shared);
    return shared;
}

ApiResponse errorResponse(int status, const std::string& message) {
    ApiResponse r;
    r.status = status;
    Json body = Json::object();
    body["error"] = message;
    r.body = body.dump();
    return r;
}

ExploreApi::ExploreApi(ApiConfig config, LookDev* lookdev)
    : config_(std::move(config)),
      lookdev_(lookdev),
      gate_(config_.renderSlots),
      previewGate_(8),
      cache_(4) {}

ExploreApi::~ExploreApi() {
    if (lookdev_ != nullptr) lookdev_->setBusyCheck(nullptr);
}

ApiResponse ExploreApi::handle(std::string_view path, const QueryParams& params) {
    try {
        if (path == "/api/config") return config();
        if (path == "/api/noise") return noise(params);
        if (path == "/api/spectrum") return spectrum(params);
        if (path == "/api/sigma") return sigma(params);
        if (path == "/api/snippets") return snippets(params);
        if (path == "/api/save") return save(params);
        if (path == "/api/preview") return preview(params);
        if (path == "/api/cancel") return cancel(params);
        return errorResponse(404, std::string(path) + ": no such endpoint");
    } catch (const std::runtime_error& e) {
        // RequestError and the shared noise checks: the request's fault, one line naming it.
        return errorResponse(400, e.what());
    } catch (const std::exception& e) {
        return errorResponse(500, e.what());
    }
}

ApiResponse ExploreApi::config() const {
    Json c = Json::object();
    c["version"] = GABORTRACE_VERSION;
    c["maxResolution"] = config_.maxResolution;
    Json ramps = Json::object();
    for (std::string_view name : colorRampNames()) {
        Json stops = Json::array();
        const ColorRamp ramp = *namedColorRamp(name);
        for (const ColorRamp::Stop& s : ramp.stops()) {
            stops.push_back(Json::array({s.position, hexColour(s.color)}));
        }
        ramps[std::string(name)] = stops;
    }
    c["colormaps"] = ramps;
    const gabor::GaborParams d;
    Json defaults = Json::object();
    defaults["type"] = std::string(gabor::toString(d.type));
    defaults["K"] = d.K;
    defaults["a"] = d.a;
    defaults["F0"] = d.F0;
    defaults["w0"] = d.w0;
    defaults["F0-range"] = Json::array({d.F0Min, d.F0Max});
    defaults["w0-range"] = Json::array({d.w0Min, d.w0Max});
    defaults["impulses"] = d.impulsesPerKernel;
    defaults["maxImpulses"] = gabor::kMaxImpulsesPerKernel;
    defaults["seed"] = d.seed;
    defaults["seeding"] = std::string(gabor::toString(d.seeding));
    defaults["window"] = std::string(gabor::toString(d.window));
    c["defaults"] = defaults;
    Json look = Json::object();
    look["available"] = lookdev_ != nullptr;
    if (lookdev_ != nullptr) {
        Json names = Json::array();
        for (const Material& m : lookdev_->scene().materials)
            names.push_back(m.name);
        look["materials"] = names;
        look["scene"] = lookdev_->label().empty() ? "default scene" : lookdev_->label();
        look["width"] = lookdev_->width();
        look["height"] = lookdev_->height();
        look["maxSpp"] = lookdev_->maxSpp();
    }
    c["lookdev"] = look;
    c["save"] = config_.saveFolder.has_value();
    c["heightView"] = findWebAsset("/three/three.module.min.js") != nullptr;
    return jsonResponse(c);
}

ApiResponse ExploreApi::noise(const QueryParams& params) {
    const auto t0 = Clock::now();
    const ViewRequest r = parseViewRequest(params, config_.maxResolution, "noise");
    auto ticket = gate_.enter(r.channel);
    if (!ticket) return supersededResponse(r.channel);
    const auto raster = this->raster(r, r.viewport, *ticket);
    if (!raster) {
        gate_.countSuperseded();
        return supersededResponse(r.channel);
    }
    const double sigma = std::sqrt(gabor::analyticVariance(r.params));
    ApiResponse out;
    if (r.format == ImageFormat::Float32) {
        out.contentType = "application/octet-stream";
        out.body.resize(raster->values.size() * sizeof(float));
        std::memcpy(out.body.data(), raster->values.data(), out.body.size());
    } else {
        const ColorRamp* ramp = r.image.ramp ? &*r.image.ramp : nullptr;
        out = pngResponse(r.height ? shadeHeightField(*raster, sigma, ramp)
                                   : mapNoise(*raster, sigma, ramp));
    }
    out.headers = {{"X-Width", std::to_string(r.image.width)},
                   {"X-Height", std::to_string(r.image.height)},
                   {"X-Sigma", fmt::format("{}", sigma)},
                   {"X-Milliseconds", fmt::format("{:.2f}", millisecondsSince(t0))}};
    return out;
}

ApiResponse ExploreApi::spectrum(const QueryParams& params) {
    const auto t0 = Clock::now();
    const ViewRequest r = parseViewRequest(params, config_.maxResolution, "spectrum");
    auto ticket = gate_.enter(r.channel);
    if (!ticket) return supersededResponse(r.channel);
    // The spectrum of the unfiltered noise at the view's scale, as `--spectrum` shows it: the
    // analytic panel is the model of exactly that.
    NoiseViewport view = r.viewport;
    view.stretch = 1.0;
    view.filtered = false;
    const auto raster = this->raster(r, view, *ticket);
    if (!raster || ticket->stale()) {
        gate_.countSuperseded();
        return supersededResponse(r.channel);
    }
    const ColorRamp* ramp = r.image.ramp ? &*r.image.ramp : nullptr;
    ApiResponse out =
        pngResponse(spectrumView(*raster, r.params, r.image.scale, r.image.spectrum, ramp));
    out.headers = {{"X-Spectrum-Zoom", fmt::format("{}", r.image.spectrum.zoom)},
                   {"X-Milliseconds", fmt::format("{:.2f}", millisecondsSince(t0))}};
    return out;
}

ApiResponse ExploreApi::sigma(const QueryParams& params) {
    const ViewRequest r = parseViewRequest(params, config_.maxResolution, "sigma");
    const double variance = gabor::analyticVariance(r.params);
    Json s = Json::object();
    s["variance"] = variance;
    s["sigma"] = std::sqrt(variance);
    s["radius"] = gabor::kernelRadius(r.params.a);
    s["radiusPixels"] = gabor::kernelRadius(r.params.a) * r.image.scale;
    s["impulseDensity"] = gabor::impulseDensity(r.params);
    const double filtered = gabor::analyticFilteredVariance(r.params, r.viewport.footprint());
    s["filteredSigma"] = std::sqrt(filtered);
    s["spectrumZoom"] = r.image.spectrum.zoom;
    // The relief H = height N / sigma on normalTexture: its RMS slope |grad H| (times the
    // normal scale), unfiltered and through the filtering view's footprint, from the gradient's
    // closed-form covariance (docs/relief.md).
    const double slope = std::abs(r.target.normalScale) * r.target.height / std::sqrt(variance);
    s["slopeRms"] = slope * std::sqrt(gabor::analyticGradientVarianceTrace(r.params));
    s["filteredSlopeRms"] =
        slope * std::sqrt(gabor::analyticGradientVarianceTrace(r.params, r.viewport.footprint()));
    return jsonResponse(s);
}

ApiResponse ExploreApi::snippets(const QueryParams& params) {
    const ViewRequest r = parseViewRequest(params, config_.maxResolution, "snippets");
    const Json definition = noiseDefinition(r.params, r.target, r.image.ramp);
    Json s = Json::object();
    s["definition"] = definition;
    s["overlay"] = overlayDocument(definition, r.target);
    s["extension"] = extensionSnippet(definition, r.target);
    Json commands = Json::object();
    commands["noise"] = noiseCommandLine(r.params, r.image, r.colouring);
    commands["render"] = renderCommandLine(lookdev_ ? lookdev_->label() : "", "overlay.json");
    s["commands"] = commands;
    return jsonResponse(s);
}

ApiResponse ExploreApi::save(const QueryParams& params) {
    const ViewRequest r = parseViewRequest(params, config_.maxResolution, "save");
    if (!config_.saveFolder) {
        return errorResponse(403, "saving is off: start the explorer with --save-dir FOLDER");
    }
    const std::filesystem::path target = confinedSavePath(*config_.saveFolder, r.name);
    const Json overlay =
        overlayDocument(noiseDefinition(r.params, r.target, r.image.ramp), r.target);
    try {
        writeSavedFile(target, overlay.dump(2) + "\n");
    } catch (const std::exception& e) {
        // The server's disk, not the request: 500 rather than the 400 of a bad field.
        return errorResponse(500, std::string("name = '") + r.name + "': " + e.what());
    }
    Json s = Json::object();
    s["saved"] = target.string();
    return jsonResponse(s);
}

ApiResponse ExploreApi::cancel(const QueryParams& params) {
    // The page calls this on every change for the views still loading the settings it left,
    // so their renders give the cores back to the views of the new settings at once.
    constexpr std::size_t kMaxNames = 16;
    const QueryFields q(params, {"channels"});
    const std::string list = q.text("channels").value_or("");
    Json cancelled = Json::array();
    std::size_t names = 0;
    for (std::size_t start = 0; start <= list.size();) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const std::string name = list.substr(start, comma - start);
        if (++names > kMaxNames) {
            throw RequestError(fmt::format("channels: at most {} names", kMaxNames));
        }
        RequestGate::checkChannelName(name);
        // A channel's requests live in one of the two gates; superseding both is harmless.
        const bool renders = gate_.supersede(name);
        const bool previews = previewGate_.supersede(name);
        // One look-dev renders for every client: leaving its preview leaves its render.
        if (previews && lookdev_) lookdev_->abandon();
        if (renders || previews) cancelled.push_back(name);
        start = comma + 1;
    }
    Json s = Json::object();
    s["cancelled"] = cancelled;
    return jsonResponse(s);
}

ApiResponse ExploreApi::preview(const QueryParams& params) {
    if (lookdev_ == nullptr) return errorResponse(404, "no look-dev scene loaded");
    const ViewRequest r = parseViewRequest(params, config_.maxResolution, "preview");
    const Scene& scene = lookdev_->scene();
    bool known = false;
    if (const auto* index = std::get_if<std::size_t>(&r.target.material)) {
        known = *index < scene.materials.size();
    } else {
        for (const Material& m : scene.materials)
            known = known || m.name == std::get<std::string>(r.target.material);
    }
    if (!known) {
        std::string names;
        for (const Material& m : scene.materials)
            names += (names.empty() ? "'" : ", '") + m.name + "'";
        const auto given = params.find("material");
        return errorResponse(400,
                             fmt::format("material = '{}': not in the scene (it has {})",
                                         given == params.end() ? "ground" : given->second, names));
    }
    auto ticket = previewGate_.enter(r.channel);
    if (!ticket) return supersededResponse(r.channel);
    const std::string overlay =
        overlayDocument(noiseDefinition(r.params, r.target, r.image.ramp), r.target).dump();
    const auto frame =
        lookdev_->frame(overlay, r.haveSpp, kPreviewWait, [&] { return ticket->stale(); });
    if (!frame) {
        if (ticket->stale()) {
            previewGate_.countSuperseded();
            return supersededResponse(r.channel);
        }
        return errorResponse(504, "the preview render did not produce a frame in time");
    }
    if (!frame->error.empty()) return errorResponse(400, frame->error);
    ApiResponse out = pngResponse(frame->image);
    out.headers = {{"X-Spp", std::to_string(frame->spp)},
                   {"X-Done", frame->done ? "1" : "0"},
                   {"X-Job", std::to_string(frame->job)},
                   {"X-First-Frame-Ms", fmt::format("{:.1f}", frame->firstFrameMs)}};
    return out;
}

}  // namespace gabortrace::explore
