# Sanitizer and fuzzing builds (docs/robustness.md).
#
# GABORTRACE_SANITIZE: OFF, ON (= address,undefined) or a list for -fsanitize= such as
# "thread". It instruments the renderer, the tests and the fuzz targets; noise/ is
# instrumented too unless GABORTRACE_SANITIZE_NOISE is OFF (its Highway files compile once per
# SIMD target, which is slow under a sanitizer). GABORTRACE_FUZZ (clang only, ON by default
# with clang) adds libFuzzer's coverage instrumentation (-fsanitize=fuzzer-no-link) to every
# library, so one build serves both the sanitized test suite and the fuzz targets.
set(GABORTRACE_SANITIZE OFF CACHE STRING
    "Sanitizers: OFF, ON (= address,undefined), or a -fsanitize= list such as thread")
option(GABORTRACE_SANITIZE_NOISE "Instrument noise/ as well when sanitizing" ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(_gabortrace_fuzz_default ON)
else()
    set(_gabortrace_fuzz_default OFF)
endif()
option(GABORTRACE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)"
       ${_gabortrace_fuzz_default})
if(GABORTRACE_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GABORTRACE_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
endif()

set(GABORTRACE_SANITIZER_LIST "")
if(GABORTRACE_SANITIZE STREQUAL "ON")
    set(GABORTRACE_SANITIZER_LIST "address,undefined")
elseif(GABORTRACE_SANITIZE AND NOT GABORTRACE_SANITIZE STREQUAL "OFF")
    set(GABORTRACE_SANITIZER_LIST "${GABORTRACE_SANITIZE}")
endif()

# Applies the instrumentation to every target defined after the call in this directory and
# below (add_compile_options semantics).
macro(gabortrace_instrument)
    if(GABORTRACE_SANITIZER_LIST)
        # -fno-sanitize-recover: a UBSan report fails the test that triggers it instead of
        # scrolling past in its output.
        add_compile_options(-fsanitize=${GABORTRACE_SANITIZER_LIST} -fno-omit-frame-pointer
                            -fno-sanitize-recover=all)
        add_link_options(-fsanitize=${GABORTRACE_SANITIZER_LIST})
    endif()
    if(GABORTRACE_FUZZ)
        add_compile_options(-fsanitize=fuzzer-no-link)
    endif()
endmacro()
