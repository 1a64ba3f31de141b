# Unit tests (GoogleTest, one executable per area) and image-difference tests (CTest + idiff).
include(GoogleTest)

# gabortrace_add_gtest(NAME SOURCES a.cpp b.cpp LIBS x y [LABELS l1 l2])
function(gabortrace_add_gtest name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main gabortrace_warnings)
    target_compile_definitions(${name} PRIVATE
        GABORTRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        GABORTRACE_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

# Shared assets live beside the project root in ../shared; tests that need them skip
# (GTEST_SKIP with a message) when the folder is absent, as in a user's lone clone.
set(GABORTRACE_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Shared test assets")

# Test helpers shared by the renderer modules' tests (scene builders, test scenes).
add_library(gabortrace_test_support INTERFACE)
target_include_directories(gabortrace_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(gabortrace_test_support INTERFACE
    GABORTRACE_SHARED_DIR="${GABORTRACE_SHARED_DIR}")

# gabortrace_add_module_tests(MODULE [LIBS extra...]): every *_test.cpp in tests/MODULE joins
# one executable MODULE_tests, linked to that renderer module (and what its helpers need).
function(gabortrace_add_module_tests module)
    cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
    gabortrace_add_gtest(${module}_tests SOURCES ${sources}
                         LIBS gabortrace_${module} gabortrace_test_support ${T_LIBS}
                         LABELS renderer ${module})
endfunction()

add_subdirectory(noise)
# One folder (and executable) per renderer module, bottom to top. A test links the module it
# tests; those whose test scenes render (support/render_test_scenes.h) link render too.
gabortrace_add_module_tests(sampling)
# The compression tests encode their data with Draco's and meshoptimizer's encoders; Draco's
# static archive comes with gabortrace_scene (renderer/CMakeLists.txt says why not libdraco.so).
gabortrace_add_module_tests(scene LIBS meshoptimizer::meshoptimizer)
gabortrace_add_module_tests(geometry LIBS gabortrace_render gabortrace_aliasing)
gabortrace_add_module_tests(shading LIBS gabortrace_render)
gabortrace_add_module_tests(render LIBS gabortrace_output gabortrace_aliasing)
gabortrace_add_module_tests(output)
gabortrace_add_module_tests(aliasing)
# The explorer's API against a real server; its helpers load the default scene as the command
# does (cli's scene set-up) and speak HTTP with cpp-httplib's client.
gabortrace_add_module_tests(explore LIBS gabortrace_cli PkgConfig::HTTPLIB)
# stb_image (decoding the API's PNGs) from libstb.so through scene, for the reason given in
# renderer/CMakeLists.txt: only its header here.
target_include_directories(explore_tests PRIVATE ${STB_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/renderer/cli
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_compile_definitions(explore_tests PRIVATE GABORTRACE_EXE="$<TARGET_FILE:gabortrace>")
# Unity builds (CMAKE_UNITY_BUILD, the sanitized tree): test files that define a file-local
# name (kInf, kSize, testData, ...) another test file of their executable also defines compile
# alone, one of each pair.
set_source_files_properties(
    aliasing/ground_truth_cache_test.cpp geometry/render_scene_test.cpp
    geometry/robustness_test.cpp render/render_clamp_test.cpp render/render_convergence_test.cpp
    scene/gltf_loader_test.cpp scene/gltf_pose_test.cpp
    PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_subdirectory(architecture)
add_subdirectory(image)
add_subdirectory(cli)
add_subdirectory(assets)
add_subdirectory(threads)
add_subdirectory(experiments)
if(GABORTRACE_FUZZ)
    add_subdirectory(fuzz)
endif()
