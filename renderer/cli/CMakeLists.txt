# The `gabortrace` command: one subcommand per file.
add_executable(gabortrace
    main.cpp

)
target_link_libraries(gabortrace PRIVATE gabortrace_renderer CLI11::CLI11 fmt::fmt TBB::tbb
                                         gabortrace_warnings)
# The executable lands at the top of the build tree, where the README and tests look for it.
set_target_properties(gabortrace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
