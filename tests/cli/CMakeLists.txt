# Tests that run the `gabortrace` command as a user would: every *_test.cpp here joins one
# executable, which finds the binary through GABORTRACE_BINARY_DIR.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(cli_tests)
    # Unity builds: its `joined` and kSource are also defined by other files of cli_tests.
    set_source_files_properties(render_cli_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    gabortrace_add_gtest(cli_tests SOURCES ${cli_tests} LIBS gabortrace_renderer gabortrace_test_support LABELS cli)
    add_dependencies(cli_tests gabortrace)
    # explore_cli_test talks HTTP to the running command.
    target_link_libraries(cli_tests PRIVATE PkgConfig::HTTPLIB)
    target_compile_definitions(cli_tests PRIVATE
        GABORTRACE_EXE="$<TARGET_FILE:gabortrace>"
        GABORTRACE_SHARED_DIR="${GABORTRACE_SHARED_DIR}")
endif()
