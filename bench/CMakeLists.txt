# Google Benchmark programs, one executable per *_bench.cpp. Figures go to
# docs/performance.md; nothing here is timed by the test suite.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE gabortrace_renderer benchmark::benchmark
                                          gabortrace_warnings)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/noise/src)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
