// Saving overlays only into the folder named on the command line, and the look-dev preview:
// 1 sample first, refined while nothing changes, restarted when the noise changes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_test_util.h"
#include "explore_test_server.h"
#include "scene/overlay.h"

namespace gabortrace::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

TEST(ExploreSave, WritesOnlyPlainNamesInsideTheSaveFolder) {
    ScratchFolder scratch("explore_save");
    const fs::path folder = scratch / "saves";
    fs::create_directories(folder);
    explore::ApiConfig config;
    config.saveFolder = folder;
    TestServer server(config, false);
    auto ok = server.client().Get("/api/save?name=stripes.json&type=anisotropic&material=gold");
    ASSERT_TRUE(ok);
    ASSERT_EQ(ok->status, 200) << ok->body;
    ASSERT_TRUE(fs::is_regular_file(folder / "stripes.json"));
    const NoiseOverlay overlay = NoiseOverlay::load(folder / "stripes.json");
    EXPECT_EQ(overlay.noiseCount(), 1u);

    fs::create_symlink(scratch / "outside.json", folder / "link.json");
    for (const char* name : {"../escape.json", "..%2Fescape.json", "sub/x.json", "%2Ftmp%2Fx.json",
                             ".hidden.json", "noext", "x.json.sh", "link.json", ""}) {
        auto r = server.client().Get((std::string("/api/save?name=") + name).c_str());
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 400) << name << ": " << r->body;
        EXPECT_NE(r->body.find("name = "), std::string::npos) << r->body;
    }
    EXPECT_FALSE(fs::exists(scratch / "escape.json"));
    EXPECT_FALSE(fs::exists(scratch / "outside.json"));
    EXPECT_FALSE(fs::exists("/tmp/x.json") &&
                 fs::last_write_time("/tmp/x.json") > fs::last_write_time(folder / "stripes.json"));
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder))
        ++files;
    EXPECT_EQ(files, 2u);  // stripes.json and the symlink, nothing else

    TestServer noSaving({}, false);
    EXPECT_EQ(noSaving.client().Get("/api/save?name=a.json")->status, 403);
}

TEST(ExplorePreview, FirstFrameAtOneSampleThenRefinedThenRestartedOnChange) {
    TestServer server;
    auto first = server.client().Get("/api/preview?type=anisotropic&seed=11&channel=p1");
    ASSERT_TRUE(first);
    ASSERT_EQ(first->status, 200) << first->body;
    const DecodedPng png = decodePng(first->body);
    EXPECT_EQ(png.width, 320);
    EXPECT_EQ(png.height, 180);
    const int spp = std::stoi(first->get_header_value("X-Spp"));
    const int job = std::stoi(first->get_header_value("X-Job"));
    EXPECT_GE(spp, 1);
    auto later = server.client().Get(
        ("/api/preview?type=anisotropic&seed=11&channel=p1&spp=" + std::to_string(spp)).c_str());
    ASSERT_TRUE(later);
    EXPECT_GT(std::stoi(later->get_header_value("X-Spp")), spp);
    EXPECT_EQ(std::stoi(later->get_header_value("X-Job")), job);

    auto changed = server.client().Get("/api/preview?type=anisotropic&seed=12&channel=p1");
    ASSERT_TRUE(changed);
    EXPECT_GT(std::stoi(changed->get_header_value("X-Job")), job);
    EXPECT_EQ(changed->get_header_value("X-Spp"), "1");
    const DecodedPng other = decodePng(changed->body);
    ASSERT_EQ(other.pixels.size(), png.pixels.size());
    EXPECT_NE(other.pixels, png.pixels) << "a different seed left the ground unchanged";
}

TEST(ExplorePreview, CancellingThePreviewAbandonsItsRenderAndTheNextRequestStartsOver) {
    TestServer server;
    const std::string query = "/api/preview?type=anisotropic&seed=21&channel=p2";
    auto first = server.client().Get(query.c_str());
    ASSERT_TRUE(first);
    ASSERT_EQ(first->status, 200) << first->body;
    const int job = std::stoi(first->get_header_value("X-Job"));
    auto cancel = server.client().Get("/api/cancel?channels=p2");
    ASSERT_TRUE(cancel);
    ASSERT_EQ(cancel->status, 200) << cancel->body;
    EXPECT_NE(cancel->body.find("p2"), std::string::npos) << cancel->body;
    // The same settings again: a new job from its first sample, not the old one refined.
    auto again = server.client().Get(query.c_str());
    ASSERT_TRUE(again);
    ASSERT_EQ(again->status, 200) << again->body;
    EXPECT_GT(std::stoi(again->get_header_value("X-Job")), job);
    EXPECT_EQ(again->get_header_value("X-Spp"), "1");
    EXPECT_EQ(decodePng(again->body).pixels, decodePng(first->body).pixels)
        << "the same overlay at 1 spp renders the same frame";
}

}  // namespace
}  // namespace gabortrace::test
