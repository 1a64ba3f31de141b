// A slider storm must not queue minutes of work: newer requests on a channel supersede older
// ones (409, the render stopped between rows), and clients on different channels are served
// side by side with the right images.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <future>

#include <nlohmann/json.hpp>

#include "explore/raster_cache.h"
#include "explore/request_gate.h"
#include "explore_test_server.h"
#include "gabor/noise.h"
#include "output/noise_image.h"

namespace gabortrace::test {
namespace {

using Clock = std::chrono::steady_clock;

TEST(ExploreConcurrency, ANewerRequestSupersedesTheRenderInProgress) {
    TestServer server({}, false);
    // About 4 M evaluations at 1024 impulses per kernel: many seconds of work on 2 cores.
    const auto t0 = Clock::now();
    auto slow = std::async(std::launch::async, [&] {
        return server.client().Get("/api/noise?res=2048&impulses=1024&channel=storm&format=f32");
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    auto fast = server.client().Get("/api/noise?res=32&channel=storm&format=f32");
    auto slowRes = slow.get();
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    ASSERT_TRUE(fast && slowRes);
    EXPECT_EQ(fast->status, 200);
    EXPECT_EQ(slowRes->status, 409) << slowRes->body.substr(0, 200);
    EXPECT_NE(slowRes->body.find("superseded"), std::string::npos);
    EXPECT_LT(seconds, 5.0) << "the superseded render kept running";
    EXPECT_GE(server.server().api().gate().superseded(), 1u);
}

TEST(ExploreConcurrency, CancelStopsTheNamedChannelsRendersAndNoOthers) {
    TestServer server({}, false);
    const auto t0 = Clock::now();
    auto stale = std::async(std::launch::async, [&] {
        return server.client().Get("/api/noise?res=2048&impulses=1024&channel=height&format=f32");
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    auto cancel = server.client().Get("/api/cancel?channels=height,filtered,never-used");
    ASSERT_TRUE(cancel);
    ASSERT_EQ(cancel->status, 200) << cancel->body;
    // Only channels that have seen a request are reported; the others are no-ops.
    EXPECT_EQ(nlohmann::json::parse(cancel->body)["cancelled"],
              nlohmann::json::parse(R"(["height"])"));
    auto staleRes = stale.get();
    ASSERT_TRUE(staleRes);
    EXPECT_EQ(staleRes->status, 409);
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 5.0);
    // The channel stays usable, and other channels were not touched.
    auto next = server.client().Get("/api/noise?res=16&channel=height&format=f32");
    ASSERT_TRUE(next);
    EXPECT_EQ(next->status, 200);

    for (const char* bad :
         {"/api/cancel?channels=a/b", "/api/cancel?channels=a,,b", "/api/cancel?channel=x",
          "/api/cancel?channels=a,b,c,d,e,f,g,h,i,j,k,l,m,n,o,p,q"}) {
        auto r = server.client().Get(bad);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 400) << bad;
    }
}

TEST(ExploreConcurrency, NoiseAndSpectrumAtOnceRenderTheRasterOnce) {
    TestServer server({}, false);
    const std::string q = "res=512&impulses=256&seed=5";
    auto spectrum = std::async(std::launch::async,
                               [&] { return server.client().Get(("/api/spectrum?" + q).c_str()); });
    auto noise = std::async(std::launch::async, [&] {
        return server.client().Get(("/api/noise?format=f32&" + q).c_str());
    });
    auto s = spectrum.get();
    auto n = noise.get();
    ASSERT_TRUE(s && n);
    EXPECT_EQ(s->status, 200);
    EXPECT_EQ(n->status, 200);
    const explore::RasterCache& cache = server.server().api().cache();
    EXPECT_EQ(cache.claims(), 1u) << "both requests rendered the raster";
    EXPECT_EQ(cache.hits(), 1u);
}

TEST(RasterCacheClaims, AWaiterTakesAnAbandonedClaimAndAStaleOneLeaves) {
    explore::RasterCache cache(4);
    bool claimed = false;
    ASSERT_EQ(cache.acquire("k", {}, claimed), nullptr);
    ASSERT_TRUE(claimed);
    // A second request for the same raster waits while the first renders it...
    auto waiter = std::async(std::launch::async, [&] {
        bool mine = false;
        auto r = cache.acquire("k", {}, mine);
        return std::pair{r, mine};
    });
    EXPECT_EQ(waiter.wait_for(std::chrono::milliseconds(100)), std::future_status::timeout);
    // ...and renders it itself when the first gives up.
    cache.abandon("k");
    const auto [raster, mine] = waiter.get();
    EXPECT_EQ(raster, nullptr);
    EXPECT_TRUE(mine);
    // One that becomes stale while waiting leaves without a claim.
    std::atomic<bool> stale{false};
    auto leaver = std::async(std::launch::async, [&] {
        bool c = true;
        auto r = cache.acquire(
            "k", [&] { return stale.load(); }, c);
        return std::pair{r, c};
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stale = true;
    const auto [none, notMine] = leaver.get();
    EXPECT_EQ(none, nullptr);
    EXPECT_FALSE(notMine);
    // The raster arrives: whoever asks next gets it.
    auto made = std::make_shared<const NoiseRaster>();
    cache.insert("k", made);
    EXPECT_EQ(cache.acquire("k", {}, claimed), made);
    EXPECT_FALSE(claimed);
    EXPECT_EQ(cache.claims(), 2u);
}

TEST(ExploreConcurrency, AStormLeavesOnlyTheLastRequestRendering) {
    TestServer server({}, false);
    std::vector<std::future<httplib::Result>> storm;
    const auto t0 = Clock::now();
    for (int i = 0; i < 12; ++i) {
        storm.push_back(std::async(std::launch::async, [&, i] {
            return server.client().Get(
                ("/api/noise?res=1024&impulses=256&channel=slider&seed=" + std::to_string(i))
                    .c_str());
        }));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    int ok = 0, superseded = 0;
    for (auto& f : storm) {
        auto r = f.get();
        ASSERT_TRUE(r);
        ok += r->status == 200;
        superseded += r->status == 409;
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_EQ(ok + superseded, 12);
    EXPECT_GE(superseded, 9);  // scheduling may let the first few finish; most must not run
    EXPECT_GE(ok, 1);
    // Twelve full renders take tens of seconds on 2 cores.
    EXPECT_LT(seconds, 12.0);
}

TEST(ExploreConcurrency, ClientsOnDifferentChannelsGetTheirOwnImages) {
    TestServer server({}, false);
    std::vector<std::future<httplib::Result>> clients;
    for (int i = 0; i < 4; ++i) {
        clients.push_back(std::async(std::launch::async, [&, i] {
            return server.client().Get(("/api/noise?res=48&format=f32&channel=c" +
                                        std::to_string(i) + "&seed=" + std::to_string(i + 1))
                                           .c_str());
        }));
    }
    for (int i = 0; i < 4; ++i) {
        auto r = clients[i].get();
        ASSERT_TRUE(r);
        ASSERT_EQ(r->status, 200);
        gabor::GaborParams p;
        p.seed = static_cast<std::uint32_t>(i + 1);
        const NoiseRaster expected = renderNoise(gabor::GaborNoise(p), 48, 48, 1.0);
        std::vector<float> got(expected.values.size());
        ASSERT_EQ(r->body.size(), got.size() * sizeof(float));
        std::memcpy(got.data(), r->body.data(), r->body.size());
        EXPECT_EQ(got, expected.values) << "client " << i;
    }
}

TEST(ExploreConcurrency, AtMostTheSlotsRenderAtOnce) {
    explore::RequestGate gate(2);
    auto a = gate.enter("a");
    auto b = gate.enter("b");
    ASSERT_TRUE(a && b);
    EXPECT_EQ(gate.running(), 2);
    std::atomic<bool> entered{false};
    auto c = std::async(std::launch::async, [&] {
        auto t = gate.enter("c");
        entered = true;
        return t.has_value();
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_FALSE(entered) << "a third render started beside two";
    a.reset();
    EXPECT_TRUE(c.get());
    // A waiter superseded on its channel leaves without a slot.
    auto d = std::async(std::launch::async, [&] { return gate.enter("b").has_value(); });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_TRUE(b->stale());
}

}  // namespace
}  // namespace gabortrace::test
