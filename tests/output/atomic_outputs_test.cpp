// A run's outputs all or nothing: atomic text files, a set of files removed together, and a
// staging folder whose files reach the destination only on commit and is gone afterwards.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "gltf_test_builder.h"
#include "output/atomic_outputs.h"

namespace gabortrace {
namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

int entries(const fs::path& dir) {
    return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicOutputs, TextFileIsWrittenWholeAndLeavesNoTemporary) {
    const auto dir = test::freshTestDir();
    writeTextAtomic(dir / "a.json", "{}\n");
    EXPECT_EQ(readText(dir / "a.json"), "{}\n");
    EXPECT_EQ(entries(dir), 1);
    EXPECT_THROW(writeTextAtomic(dir / "missing" / "a.json", "x"), std::runtime_error);
}

TEST(AtomicOutputs, FailedWriteRemovesTheSetsEarlierFiles) {
    const auto dir = test::freshTestDir();
    OutputSet outputs;
    outputs.write(dir / "1.txt", [&] { writeTextAtomic(dir / "1.txt", "one"); });
    EXPECT_THROW(outputs.write(dir / "2.txt", [] { throw std::runtime_error("no"); }),
                 std::runtime_error);
    EXPECT_FALSE(fs::exists(dir / "1.txt"));
    EXPECT_TRUE(outputs.written().empty());
}

TEST(AtomicOutputs, StagedFilesReachTheFolderOnlyOnCommit) {
    const auto dir = test::freshTestDir();
    writeTextAtomic(dir / "old.txt", "kept");
    {
        StagingFolder staging(dir, ".staging-");
        writeTextAtomic(staging / "manifest.json", "m");
        writeTextAtomic(staging / "image.exr", "i");
        EXPECT_FALSE(fs::exists(dir / "manifest.json"));
        staging.commit(dir, "manifest.json");
    }
    EXPECT_EQ(readText(dir / "manifest.json"), "m");
    EXPECT_EQ(readText(dir / "image.exr"), "i");
    EXPECT_EQ(readText(dir / "old.txt"), "kept");
    EXPECT_EQ(entries(dir), 3);  // the staging folder is gone

    {
        StagingFolder staging(dir, ".staging-");
        writeTextAtomic(staging / "image.exr", "new");
    }  // a run that fails before commit
    EXPECT_EQ(readText(dir / "image.exr"), "i");
    EXPECT_EQ(entries(dir), 3);
}

}  // namespace
}  // namespace gabortrace
