cmake_minimum_required(VERSION 3.25)
project(gabortrace VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Physically based path tracer with filtered Gabor noise")

if(NOT DEFINED CMAKE_CXX_STANDARD)
    set(CMAKE_CXX_STANDARD 20)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GABORTRACE_BUILD_TESTS "Build the test suite" ON)
option(GABORTRACE_BUILD_BENCH "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)
include(Warnings)
include(Sanitizers)

# With GABORTRACE_SANITIZE_NOISE OFF the noise library (pure arithmetic on fixed-size stack
# arrays, whose Highway files compile once per SIMD target) is linked uninstrumented and
# everything after it is instrumented.
if(GABORTRACE_SANITIZE_NOISE)
    gabortrace_instrument()
endif()
add_subdirectory(noise)
if(GABORTRACE_SANITIZE_NOISE AND GABORTRACE_SANITIZER_LIST)
    # clang 14 spends over ten minutes on one Highway file under ASan at -O1 (35 s at -O0):
    # the instrumented noise library is compiled without optimisation.
    target_compile_options(gabor_noise PRIVATE -O0)
endif()
if(NOT GABORTRACE_SANITIZE_NOISE)
    gabortrace_instrument()
endif()
add_subdirectory(renderer)

if(GABORTRACE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(GABORTRACE_BUILD_BENCH)
    add_subdirectory(bench)
endif()
