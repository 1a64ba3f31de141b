# noise/: the pure Gabor noise library. Depends on GLM, Highway and FFTW only.
add_library(gabor_noise
    src/params.cpp
    src/noise.cpp
    src/noise_fast.cpp
    src/statistics.cpp
    src/spectrum.cpp
)
add_library(gabor::noise ALIAS gabor_noise)
target_include_directories(gabor_noise PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gabor_noise
    PUBLIC glm::glm
    PRIVATE hwy::hwy hwy::hwy_contrib PkgConfig::FFTW3 gabortrace_warnings)
