# libFuzzer targets (docs/robustness.md), built when GABORTRACE_FUZZ is ON (clang). They sit
# with the tests because they are tests: each replays its regression corpus
# (tests/data/fuzz-regressions/<name>/, one minimised input per bug found) and fuzzes for a
# bounded time under CTest (label "fuzz"); scripts/fuzz runs them for longer. In a build with
# GABORTRACE_SANITIZE they run under ASan + UBSan, which is how CI builds them.
# 15 s: in CI this is a smoke run from the seeds (each target starts, reaches its checks and
# runs a few thousand inputs beside the regression replay); campaigns are scripts/fuzz's.
set(GABORTRACE_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzz target runs under CTest")
set(GABORTRACE_FUZZ_TARGETS gltf overlay noise_definition noise_command part_file)
set(_fuzz_libs_gltf gabortrace_cli)
set(_fuzz_libs_overlay gabortrace_render)
set(_fuzz_libs_noise_definition gabortrace_scene)
set(_fuzz_libs_noise_command gabortrace_cli)
set(_fuzz_libs_part_file gabortrace_output)
set(_fuzz_dict_noise_command noise_command.dict)
set(_fuzz_dict_part_file part_file.dict)
# What scripts/fuzz reads: one line per target, "NAME EXECUTABLE DICTIONARY".
set(_fuzz_list "")
foreach(name ${GABORTRACE_FUZZ_TARGETS})
    add_executable(fuzz_${name} fuzz_${name}.cpp fuzz_support.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${_fuzz_libs_${name}} gabortrace_render
                                               gabortrace_warnings)
    # fuzz_support links the render module; the scene module's private nlohmann-json is
    # needed by the noise-definition target, which reads JSON itself.
    target_link_libraries(fuzz_${name} PRIVATE nlohmann_json::nlohmann_json)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                  ${PROJECT_BINARY_DIR}/fuzz)
    if(DEFINED _fuzz_dict_${name})
        set(dict ${CMAKE_CURRENT_SOURCE_DIR}/${_fuzz_dict_${name}})
    else()
        set(dict ${CMAKE_CURRENT_SOURCE_DIR}/gltf.dict)
    endif()
    string(APPEND _fuzz_list "${name} ${PROJECT_BINARY_DIR}/fuzz/fuzz_${name} ${dict}\n")
    set(runner ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}> ${name}
               ${dict} ${PROJECT_BINARY_DIR}/fuzz/${name} ${GABORTRACE_SHARED_DIR})
    add_test(NAME fuzz_${name}_regressions COMMAND ${runner} replay)
    set_tests_properties(fuzz_${name}_regressions PROPERTIES LABELS fuzz TIMEOUT 300)
    add_test(NAME fuzz_${name} COMMAND ${runner} ${GABORTRACE_FUZZ_SECONDS})
    math(EXPR timeout "${GABORTRACE_FUZZ_SECONDS} * 2 + 120")
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/fuzz/targets.txt "${_fuzz_list}")
