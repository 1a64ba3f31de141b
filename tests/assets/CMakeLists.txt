# Renders of the Khronos sample models in ../shared/assets (label `assets`): each skips with a
# message when the folder is absent, as in a user's lone clone.
gabortrace_add_gtest(gltf_assets_tests SOURCES gltf_assets_test.cpp
                     LIBS gabortrace_renderer gabortrace_test_support LABELS assets)
add_dependencies(gltf_assets_tests gabortrace)
target_include_directories(gltf_assets_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(gltf_assets_tests PRIVATE
    GABORTRACE_EXE="$<TARGET_FILE:gabortrace>"
    GABORTRACE_SHARED_DIR="${GABORTRACE_SHARED_DIR}")
