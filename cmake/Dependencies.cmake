# Finds every dependency of DESIGN.md §2 (Debian 12 packages) up front, so that a missing
# package fails the configure step with a message naming the package to install.

function(gabortrace_require found pkg what)
    if(NOT ${found})
        message(FATAL_ERROR
            "gabortrace: ${what} not found. Install the Debian package '${pkg}' "
            "(or run scripts/setup-deps as root).")
    endif()
endfunction()

find_package(PkgConfig QUIET)
gabortrace_require(PKG_CONFIG_FOUND pkg-config "pkg-config")

find_package(glm CONFIG QUIET)
gabortrace_require(glm_FOUND libglm-dev "GLM")

find_package(hwy CONFIG QUIET)
gabortrace_require(hwy_FOUND libhwy-dev "Highway")

pkg_check_modules(FFTW3F QUIET IMPORTED_TARGET GLOBAL fftw3f)
gabortrace_require(FFTW3F_FOUND libfftw3-dev "FFTW (fftw3f)")
pkg_check_modules(FFTW3 QUIET IMPORTED_TARGET GLOBAL fftw3)
gabortrace_require(FFTW3_FOUND libfftw3-dev "FFTW (fftw3)")

find_package(TBB CONFIG QUIET)
gabortrace_require(TBB_FOUND libtbb-dev "oneTBB")

find_package(embree 3 CONFIG QUIET)
gabortrace_require(embree_FOUND libembree-dev "Embree 3")

find_package(OpenImageIO CONFIG QUIET)
gabortrace_require(OpenImageIO_FOUND libopenimageio-dev "OpenImageIO")
# Debian's OpenImageIO target names /usr/include/opencv4, which does not exist without
# OpenCV: drop it, or every consumer fails to configure.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_oiio_inc)
    list(FILTER _oiio_inc EXCLUDE REGEX "opencv")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")
endif()

# Debian's OpenColorIO CMake config is broken; pkg-config works.
pkg_check_modules(OCIO QUIET IMPORTED_TARGET GLOBAL OpenColorIO)
gabortrace_require(OCIO_FOUND libopencolorio-dev "OpenColorIO")
if(NOT TARGET OpenColorIO::OpenColorIO)
    add_library(OpenColorIO::OpenColorIO ALIAS PkgConfig::OCIO)
endif()

find_package(TinyGLTF CONFIG QUIET)
gabortrace_require(TinyGLTF_FOUND libtinygltf-dev "tinygltf")

# Compressed meshes (KHR_draco_mesh_compression, EXT_meshopt_compression) are decoded by the
# loader itself: Debian's tinygltf is built without its Draco option.
find_package(draco CONFIG QUIET)
gabortrace_require(draco_FOUND libdraco-dev "Draco")
find_package(meshoptimizer CONFIG QUIET)
gabortrace_require(meshoptimizer_FOUND libmeshoptimizer-dev "meshoptimizer")

# stb_image (which tinygltf decodes with): its header, to read an image's size before decoding.
pkg_check_modules(STB QUIET IMPORTED_TARGET GLOBAL stb)
gabortrace_require(STB_FOUND libstb-dev "stb")

# cpp-httplib, the HTTP server of `gabortrace explore`: Debian builds it as a library (with
# TLS, zlib and brotli, whose headers its own header then includes).
pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET GLOBAL cpp-httplib)
gabortrace_require(HTTPLIB_FOUND libcpp-httplib-dev "cpp-httplib")

find_package(nlohmann_json CONFIG QUIET)
gabortrace_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann-json")

find_package(OpenEXR CONFIG QUIET)
gabortrace_require(OpenEXR_FOUND libopenexr-dev "OpenEXR")

find_package(CLI11 CONFIG QUIET)
gabortrace_require(CLI11_FOUND libcli11-dev "CLI11")

find_package(fmt CONFIG QUIET)
gabortrace_require(fmt_FOUND libfmt-dev "fmt")

if(GABORTRACE_BUILD_TESTS)
    find_package(GTest CONFIG QUIET)
    if(NOT GTest_FOUND)
        find_package(GTest QUIET)
    endif()
    gabortrace_require(GTest_FOUND libgtest-dev "GoogleTest")
    find_program(GABORTRACE_IDIFF idiff)
    gabortrace_require(GABORTRACE_IDIFF openimageio-tools "idiff (OpenImageIO tools)")
endif()

if(GABORTRACE_BUILD_BENCH)
    find_package(benchmark CONFIG QUIET)
    gabortrace_require(benchmark_FOUND libbenchmark-dev "Google Benchmark")
endif()
