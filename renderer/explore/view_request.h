// One request of the explorer's page, parsed and validated: the noise (shared checks with
// `gabortrace noise`), the image (size, scale, colouring, spectrum zoom), the view of the plane
// (pan, tilt, filtered or not), and the look-dev target. Every endpoint reads the same fields,
// so the page can send its whole state to each.
#pragma once

#include <string>

#include "explore/query_fields.h"
#include "explore/snippets.h"
#include "gabor/params.h"
#include "output/noise_image.h"
#include "output/noise_request.h"

namespace gabortrace::explore {

enum class ImageFormat { Png, Float32 };

struct ViewRequest {
    gabor::GaborParams params;
    NoiseImageSettings image;
    Colouring colouring;
    NoiseViewport viewport;  // origin (x, y), scale, stretch from tilt, filtered
    double tiltDegrees = 0.0;
    ImageFormat format = ImageFormat::Png;
    bool height = false;  // shading=height: the lit height field instead of flat colours
    std::string channel;
    MaterialTarget target;
    int haveSpp = 0;   // preview: the samples the page already shows
    std::string name;  // save: the file name
};

// Parses and checks everything; throws RequestError (or the shared checks' runtime_error)
// with one line naming the field. `channel` is the default channel of the endpoint.
ViewRequest parseViewRequest(const QueryParams& params, int maxResolution,
                             const std::string& channel);

}  // namespace gabortrace::explore
