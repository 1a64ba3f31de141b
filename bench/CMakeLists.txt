# Google Benchmark programs, one executable per *_bench.cpp. Figures go to
# docs/performance.md; nothing here is timed by the test suite. Benchmarks of the noise
# library link it alone; the others (render_bench) link the renderer.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
set(noise_benches noise_bench filter_bench surface_bench gradient_bench)
foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    if(name IN_LIST noise_benches)
        target_link_libraries(${name} PRIVATE gabor::noise benchmark::benchmark
                                              gabortrace_warnings)
    else()
        target_link_libraries(${name} PRIVATE gabortrace_renderer benchmark::benchmark
                                              gabortrace_warnings)
    endif()
    # Benchmarks compare the library's internal fast paths with its scalar references.
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/noise/src)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
