// libFuzzer target: the bytes of a part file (`gabortrace render --part`), given to `merge`'s
// reader as the one part of its job (mergeParts), so the header checks, the exact-layer
// decoding and the film they rebuild all run on damaged input. A refusal must be one line
// naming the part file; an accepted part must resolve to finite values in every layer.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "output/part_merge.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace gabortrace;
    const auto file = fuzz::writeInput("part.exr", data, size);
    try {
        const MergedRender merged = mergeParts({file});
        for (const float v : merged.film.resolve())
            if (!std::isfinite(v)) fuzz::finding("a merged part resolved to a non-finite value");
    } catch (const std::exception& e) {
        fuzz::checkRefusal(e);
        if (std::string_view(e.what()).find(file.string()) == std::string_view::npos)
            fuzz::finding(std::string("a part error without the file's name: ") + e.what());
    }
    return 0;
}
