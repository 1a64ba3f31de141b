// The GGX tables the BSDF ships as data are what computeTables() gives: the albedo tables to
// float rounding, the visible-normal shares within one candidate step (a near-tie between two
// mixtures may fall the other way under another compiler's floating point). On a mismatch the
// test writes the regenerated data file into the build folder and says where to copy it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "shading/bsdf.h"
#include "shading/ggx_tables.h"

namespace gabortrace::ggx {
namespace {

TEST(GgxTables, ShippedTablesAreTheComputedOnes) {
    const GgxTables computed = computeTables();
    const GgxTables& shipped = shippedTables();
    const std::filesystem::path regenerated =
        std::filesystem::absolute("ggx_tables_data.cpp.regenerated");
    const std::string advice = "; the computed tables are in " + regenerated.string() +
                               ": copy it over renderer/shading/ggx_tables_data.cpp if the "
                               "computation changed on purpose";
    bool same = true;
    auto near = [&](const auto& want, const auto& have, float tolerance, const char* name) {
        for (std::size_t i = 0; i < want.size(); ++i) {
            if (!(std::abs(want[i] - have[i]) <= tolerance)) {
                ADD_FAILURE() << name << "[" << i << "]: computed " << want[i] << ", shipped "
                              << have[i] << advice;
                same = false;
                return;
            }
        }
    };
    near(computed.a, shipped.a, 1e-5f, "a");
    near(computed.b, shipped.b, 1e-5f, "b");
    near(computed.aAvg, shipped.aAvg, 1e-5f, "aAvg");
    near(computed.bAvg, shipped.bAvg, 1e-5f, "bAvg");
    near(computed.metalShare, shipped.metalShare, 0.0501f, "metalShare");
    near(computed.dielectricShare, shipped.dielectricShare, 0.0501f, "dielectricShare");
    int differ = 0;
    for (std::size_t i = 0; i < computed.metalShare.size(); ++i) {
        differ += computed.metalShare[i] != shipped.metalShare[i];
        differ += computed.dielectricShare[i] != shipped.dielectricShare[i];
    }
    EXPECT_LE(differ, 8) << "visible-normal shares differing by a step" << advice;
    if (!same || differ > 8) std::ofstream(regenerated) << tablesSource(computed);
}

// The public lookups read the shipped tables, and they are physical: albedo in (0, 1], falling
// with roughness at grazing angles; the share near 1 for a smooth lobe, low for a rough one.
TEST(GgxTables, LookupsReadTheShippedTables) {
    const GgxTables& t = shippedTables();
    EXPECT_EQ(directionalAlbedo(0.5f, 0.3f, 1.0f), directionalAlbedo(t, 0.5f, 0.3f, 1.0f));
    EXPECT_EQ(averageAlbedo(0.7f, 0.04f), averageAlbedo(t, 0.7f, 0.04f));
    EXPECT_EQ(visibleNormalShare(0.5f, 0.3f, true), visibleNormalShare(t, 0.5f, 0.3f, true));
    EXPECT_NEAR(directionalAlbedo(0.9f, 0.0f, 1.0f), 1.0f, 0.01f);
    EXPECT_LT(directionalAlbedo(0.2f, 1.0f, 1.0f), directionalAlbedo(0.2f, 0.2f, 1.0f));
    EXPECT_GT(directionalAlbedo(0.2f, 1.0f, 1.0f), 0.3f);
    EXPECT_GE(visibleNormalShare(0.9f, 0.05f, true), 0.95f);
    EXPECT_LE(visibleNormalShare(0.9f, 1.0f, true), 0.2f);
}

}  // namespace
}  // namespace gabortrace::ggx
