// The explorer's JSON API (docs/explore.md), independent of the HTTP library: a GET path and
// its query fields in, a status, a content type and a body out. Validation is shared with
// `gabortrace noise` (output/noise_request.h); bad input is HTTP 400 with one line naming the
// field, a request superseded by a newer one on its channel is 409.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "explore/lookdev.h"
#include "explore/query_fields.h"
#include "explore/raster_cache.h"
#include "explore/request_gate.h"
#include "explore/view_request.h"

namespace gabortrace::explore {

struct ApiResponse {
    int status = 200;
    std::string contentType = "application/json";
    std::string body;
    std::vector<std::pair<std::string, std::string>> headers;
};

struct ApiConfig {
    int maxResolution = 2048;                         // per side, for every image
    int renderSlots = 2;                              // noise or spectrum renders running at once
    std::optional<std::filesystem::path> saveFolder;  // none: /api/save is refused
};

class ExploreApi {
public:
    // `lookdev` may be null (no preview: /api/preview answers 404).
    ExploreApi(ApiConfig config, LookDev* lookdev);
    ~ExploreApi();
    ExploreApi(const ExploreApi&) = delete;
    ExploreApi& operator=(const ExploreApi&) = delete;

    // Every endpoint is a GET; `path` without the query. Never throws.
    ApiResponse handle(std::string_view path, const QueryParams& params);

    const RequestGate& gate() const { return gate_; }
    const RasterCache& cache() const { return cache_; }
    // Supersedes every request in progress (a stopping server need not wait for big renders).
    void cancelAll() {
        gate_.supersedeAll();
        previewGate_.supersedeAll();
    }

private:
    ApiResponse noise(const QueryParams& params);
    ApiResponse spectrum(const QueryParams& params);
    ApiResponse sigma(const QueryParams& params);
    ApiResponse snippets(const QueryParams& params);
    ApiResponse save(const QueryParams& params);
    ApiResponse preview(const QueryParams& params);
    ApiResponse cancel(const QueryParams& params);
    ApiResponse config() const;
    // The raster of this request and view, from the cache or rendered (null when superseded).
    std::shared_ptr<const NoiseRaster> raster(const ViewRequest& r, const NoiseViewport& view,
                                              const RequestGate::Ticket& ticket);

    ApiConfig config_;
    LookDev* lookdev_;
    RequestGate gate_;
    // Previews wait for frames rather than computing, so they supersede each other in a gate of
    // their own instead of holding the noise renders' slots.
    RequestGate previewGate_;
    RasterCache cache_;
};

// {"error": message} with the status.
ApiResponse errorResponse(int status, const std::string& message);

}  // namespace gabortrace::explore
