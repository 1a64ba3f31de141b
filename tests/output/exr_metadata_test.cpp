// EXR header metadata: counts beyond the 32-bit ints EXR holds (a large render's ray count)
// keep their value through a write and a read, as the part-file merge and compare read them.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gltf_test_builder.h"
#include "output/image_output.h"
#include "output/part_file.h"
#include "render/film.h"

namespace gabortrace {
namespace {

TEST(ExrMetadata, CountsBeyond32BitsKeepTheirValue) {
    const auto dir = test::freshTestDir();
    ImageSpecOut spec;
    spec.width = spec.height = 2;
    spec.channels = {"Y"};
    const long long big = 5'000'000'123LL, negative = -3'000'000'000LL;
    spec.metadata.set("gabortrace:rays", big);
    spec.metadata.set("gabortrace:negative", negative);
    spec.metadata.set("gabortrace:small", 7);
    const std::vector<float> pixels(4, 0.5f);
    writeImageAtomic(dir / "m.exr", spec, pixels);

    auto in = OIIO::ImageInput::open((dir / "m.exr").string());
    ASSERT_TRUE(in);
    const OIIO::ImageSpec& s = in->spec();
    EXPECT_EQ(s.get_int_attribute("gabortrace:small", 0), 7);
    const OIIO::ParamValue* rays = s.find_attribute("gabortrace:rays");
    ASSERT_NE(rays, nullptr);
    ASSERT_EQ(rays->type(), OIIO::TypeDesc::DOUBLE);
    EXPECT_EQ(*static_cast<const double*>(rays->data()), 5'000'000'123.0);

    Metadata::Entry e{"gabortrace:rays",
                      Metadata::Entry::Kind::Float,
                      {},
                      0,
                      *static_cast<const double*>(rays->data())};
    EXPECT_EQ(e.integer(), big);
    const OIIO::ParamValue* neg = s.find_attribute("gabortrace:negative");
    ASSERT_NE(neg, nullptr);
    e.f = *static_cast<const double*>(neg->data());
    EXPECT_EQ(e.integer(), negative);
    EXPECT_EQ((Metadata::Entry{"n", Metadata::Entry::Kind::Int, {}, 42, 0.0}.integer()), 42);
    EXPECT_EQ((Metadata::Entry{"s", Metadata::Entry::Kind::String, "9", 0, 0.0}.integer()), 0);
}

// A farm part's header carries its worker's counts to the merge: read back as written.
TEST(ExrMetadata, PartHeaderReadsCountsBeyond32Bits) {
    const auto dir = test::freshTestDir();
    const Film film(2, 2, PixelRect{0, 0, 2, 2});
    Metadata md;
    md.set(std::string(kPartAttribute), 1);
    md.set(std::string(kTileAttribute), "0 0 2 2");
    md.set(std::string(kSamplesAttribute), "0 1");
    md.set("gabortrace:rays", 6'000'000'001LL);
    stagePartExr(dir / "p.exr", film, false, md).commit();
    const PartHeader part = readPartHeader(dir / "p.exr");
    const Metadata::Entry* rays = findEntry(part.metadata, "gabortrace:rays");
    ASSERT_NE(rays, nullptr);
    EXPECT_EQ(rays->integer(), 6'000'000'001LL);
}

}  // namespace
}  // namespace gabortrace
