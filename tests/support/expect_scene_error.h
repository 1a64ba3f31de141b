// Test helper: runs a loader step that must refuse its input and checks the refusal the way
// every bad-input test here wants it: a SceneError, one line, starting with the file it names,
// holding each expected fragment (the field, the problem).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene/gltf_loader.h"

namespace gabortrace::test {

// `action` must throw SceneError "<file>: ..." on one line containing every fragment.
inline void expectSceneError(const std::function<void()>& action, const std::filesystem::path& file,
                             const std::vector<std::string>& fragments) {
    try {
        action();
        ADD_FAILURE() << "succeeded without error";
    } catch (const SceneError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0u) << what;
        for (const std::string& f : fragments)
            EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' not in: " << what;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "threw something other than SceneError: " << e.what();
    }
}

// loadGltf(file) must fail that way.
inline void expectLoadError(const std::filesystem::path& file,
                            const std::vector<std::string>& fragments) {
    expectSceneError([&] { loadGltf(file); }, file, fragments);
}

}  // namespace gabortrace::test
