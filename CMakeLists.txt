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
option(GABORTRACE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)
include(Warnings)

# The noise library is pure arithmetic on fixed-size stack arrays with its own tests; its
# Highway multi-target files take minutes each to compile under ASan, so the sanitizer build
# instruments everything after it (the renderer, whose loader reads untrusted files) and
# links the noise library uninstrumented.
add_subdirectory(noise)
if(GABORTRACE_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()
add_subdirectory(renderer)

if(GABORTRACE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(GABORTRACE_BUILD_BENCH)
    add_subdirectory(bench)
endif()
