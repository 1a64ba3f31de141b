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

add_subdirectory(noise)
add_subdirectory(cli)
add_subdirectory(renderer)
add_subdirectory(experiments)
