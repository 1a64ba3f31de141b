# renderer/: scene loading, Embree tracing, textures, film and image output; uses noise/.
# Sources are listed per subsystem in renderer/sources.cmake-style blocks below.
add_library(gabortrace_renderer
    src/image_output.cpp
)
target_include_directories(gabortrace_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gabortrace_renderer
    PUBLIC gabor::noise glm::glm OpenImageIO::OpenImageIO OpenColorIO::OpenColorIO
           embree TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json TBB::tbb fmt::fmt
    PRIVATE gabortrace_warnings)
target_compile_definitions(gabortrace_renderer PUBLIC
    GABORTRACE_VERSION="${PROJECT_VERSION}"
    GABORTRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(cli)
