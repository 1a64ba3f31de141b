# renderer/: scene loading, Embree tracing, textures, film and image output; uses noise/.
# Every .cpp under src/ belongs to the library (one concept per file).
file(GLOB renderer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gabortrace_renderer ${renderer_sources})
target_include_directories(gabortrace_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gabortrace_renderer
    PUBLIC gabor::noise glm::glm OpenImageIO::OpenImageIO OpenColorIO::OpenColorIO
           embree TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json TBB::tbb fmt::fmt
    PRIVATE gabortrace_warnings)
target_compile_definitions(gabortrace_renderer PUBLIC
    GABORTRACE_VERSION="${PROJECT_VERSION}"
    GABORTRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(cli)
