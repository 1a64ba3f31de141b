// Bad requests: HTTP 400 with one line naming the field, the same line `gabortrace noise` prints
// for the same value (one piece of validation serves both), and size caps.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "explore_test_server.h"
#include "output/noise_request.h"

namespace gabortrace::test {
namespace {

using Json = nlohmann::json;

std::string errorOf(TestServer& server, const std::string& target, int* status = nullptr) {
    auto res = server.client().Get(target.c_str());
    if (!res) return "no response";
    if (status) *status = res->status;
    if (res->status != 400) return "status " + std::to_string(res->status) + ": " + res->body;
    return Json::parse(res->body)["error"];
}

struct BadCase {
    const char* query;
    const char* message;  // the start of the expected message
};

TEST(ExploreValidation, BadFieldsAre400WithTheFieldNamed) {
    TestServer server({}, false);
    const BadCase cases[] = {
        {"K=abc", "K = 'abc': not a number"},
        {"K=nan", "K = nan: must be a finite number"},
        {"a=-1", "a = -1: must be finite and > 0"},
        {"a=1e9", "a = 1e+09: must lie in [1e-6, 1e6]"},
        {"type=wavy", "type: unknown noise type 'wavy'"},
        {"seeding=odd", "seeding: unknown seeding 'odd'"},
        {"window=gaussian", "window: unknown window 'gaussian' (truncated, smooth)"},
        {"type=isotropic&w0=1", "w0: isotropic noise draws"},
        {"type=anisotropic&F0-range=0.1,0.2", "F0-range: only used by type bandlimited"},
        {"type=bandlimited&F0=0.1", "F0: bandlimited noise takes its frequencies from F0-range"},
        {"F0-range=0.2,0.1", "F0-range = 0.2: min must not exceed max"},
        {"F0-range=0.2", "F0-range = '0.2': expected two numbers MIN,MAX"},
        {"impulses=0", "impulses = 0: must lie in [1, 1024]"},
        {"impulses=2.5", "impulses = '2.5': not a whole number"},
        {"seed=-1", "seed = '-1': must be a decimal whole number"},
        {"seed=4294967296", "seed = '4294967296'"},
        {"res=0", "res = 0: each size must lie in [1, 2048]"},
        {"res=2049", "res = 2049: each size must lie in [1, 2048]"},
        {"res=64,99999", "res = 99999"},
        {"res=big", "res = 'big': expected N or W,H"},
        {"scale=0", "scale = 0: must be finite and > 0"},
        {"scale=1e-9", "scale = 1e-09: the image would span"},
        {"x=1e12", "x = 1000000000000: the view would reach"},
        {"tilt=90", "tilt = 90: must lie in [0, 89] degrees"},
        {"filter=box", "filter = 'box': expected none or analytic"},
        {"format=jpeg", "format = 'jpeg': expected png or f32"},
        {"colormap=rainbow", "colormap: unknown colour map 'rainbow'"},
        {"colormap=deep&ramp=0:%23000000,1:%23ffffff", "ramp: cannot be combined with colormap"},
        {"ramp=0:%23zzzzzz,1:%23ffffff", "ramp: "},
        {"spectrum-zoom=0.5", "spectrum-zoom = 0.5: must be finite and >= 1"},
        {"channel=a/b", "channel = 'a/b': must be 1 to 64 letters"},
        {"slot=emissiveTexture",
         "slot = 'emissiveTexture': expected baseColorTexture, metallicRoughnessTexture, "
         "normalTexture, transmissionTexture"},
        {"height=0", "height = 0: must be finite, > 0 and at most 1e6"},
        {"height=2e6", "height = 2000000: must be finite, > 0 and at most 1e6"},
        {"normal-scale=inf", "normal-scale = inf: must be finite"},
        {"normal-scale=-1e7", "normal-scale = -10000000: must be finite"},
        {"bogus=1", "bogus: unknown field"},
        {"K=1&K=2", "K: given more than once"},
    };
    for (const BadCase& c : cases) {
        for (const char* endpoint : {"/api/noise", "/api/sigma", "/api/snippets"}) {
            int status = 0;
            const std::string message =
                errorOf(server, std::string(endpoint) + "?" + c.query, &status);
            EXPECT_EQ(status, 400) << endpoint << "?" << c.query;
            EXPECT_EQ(message.rfind(c.message, 0), 0u)
                << endpoint << "?" << c.query << "\n  got:      " << message
                << "\n  expected: " << c.message << "...";
            EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
        }
    }
}

TEST(ExploreValidation, TheMessagesAreTheNoiseCommandsWithoutItsDashes) {
    // The CLI runs the same function with the prefix "--"; the command's own test
    // (noise_cli_test) checks what it prints, so matching the function is matching the command.
    TestServer server({}, false);
    NoiseFields f;
    f.type = "isotropic";
    f.w0 = 1.0;
    std::string cli;
    try {
        noiseParamsFromFields(f, gabor::GaborParams{}, "--");
    } catch (const std::runtime_error& e) {
        cli = e.what();
    }
    ASSERT_FALSE(cli.empty());
    std::string stripped = cli;
    for (std::size_t at; (at = stripped.find("--")) != std::string::npos;)
        stripped.erase(at, 2);
    EXPECT_EQ(errorOf(server, "/api/noise?type=isotropic&w0=1"), stripped);
}

TEST(ExploreValidation, OversizedRequestsAreRefused) {
    explore::ApiConfig small;
    small.maxResolution = 256;
    TestServer server(small, false);
    EXPECT_EQ(errorOf(server, "/api/noise?res=257"), "res = 257: each size must lie in [1, 256]");
    EXPECT_EQ(errorOf(server, "/api/spectrum?res=256,300"),
              "res = 300: each size must lie in [1, 256]");
    // A request line beyond httplib's limit (8 KiB) never reaches the API.
    auto res = server.client().Get(("/api/noise?name=" + std::string(10000, 'x')).c_str());
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 414);
}

TEST(ExploreValidation, PreviewNamesAMissingMaterial) {
    TestServer server;
    EXPECT_EQ(errorOf(server, "/api/preview?material=Gorund")
                  .rfind("material = 'Gorund': not in the scene (it has 'ground'", 0),
              0u);
    EXPECT_EQ(errorOf(server, "/api/preview?material=99").rfind("material = '99'", 0), 0u);
    TestServer noScene({}, false);
    int status = 0;
    errorOf(noScene, "/api/preview", &status);
    EXPECT_EQ(status, 404);
}

}  // namespace
}  // namespace gabortrace::test
