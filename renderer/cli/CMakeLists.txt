# The `gabortrace` command: main.cpp plus one file per subcommand (*_command.cpp).
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gabortrace ${cli_sources})
target_link_libraries(gabortrace PRIVATE gabortrace_aliasing CLI11::CLI11 fmt::fmt TBB::tbb
                                         gabortrace_warnings)
# The executable lands at the top of the build tree, where the README and tests look for it.
set_target_properties(gabortrace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
