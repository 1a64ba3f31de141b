# noise/: the pure Gabor noise library. Depends on GLM, Highway and FFTW only.
# Every .cpp under src/ belongs to the library (one concept per file).
file(GLOB noise_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gabor_noise ${noise_sources})
add_library(gabor::noise ALIAS gabor_noise)
target_include_directories(gabor_noise PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gabor_noise
    PUBLIC glm::glm
    PRIVATE hwy::hwy hwy::hwy_contrib PkgConfig::FFTW3 gabortrace_warnings)
# No unity build for noise/ (CMAKE_UNITY_BUILD, used by the sanitized tree): its Highway files
# include themselves once per SIMD target (foreach_target.h), and its files keep file-local
# helpers of the same names (kPi, finite3) that one unity file would define twice.
set_target_properties(gabor_noise PROPERTIES UNITY_BUILD OFF)
