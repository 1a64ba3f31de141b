# The `gabortrace` command: main.cpp plus one file per subcommand (*_command.cpp). Everything
# but main.cpp is a library too, so that the fuzz targets (tests/fuzz) drive the same scene
# set-up and flag parsing as the command.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(gabortrace_cli STATIC ${cli_sources})
target_link_libraries(gabortrace_cli PUBLIC gabortrace_aliasing gabortrace_explore CLI11::CLI11 fmt::fmt TBB::tbb
                                     PRIVATE gabortrace_warnings)
add_dependencies(gabortrace_cli gabortrace_module_check)
# Unity builds (the sanitized tree): these define file-local names (fail, given, kMaxSpp,
# kMaxResolution, ...) that another file of the library also defines, so they compile alone.
set_source_files_properties(noise_command.cpp noise_options.cpp plane_command.cpp
                            render_command.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_executable(gabortrace main.cpp)
target_link_libraries(gabortrace PRIVATE gabortrace_cli gabortrace_warnings)
# The executable lands at the top of the build tree, where the README and tests look for it.
set_target_properties(gabortrace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
