# renderer/: the path tracer, one library per concern (docs/architecture.md). Each module is a
# folder whose headers sit beside its sources and are included as "module/file.h"; it links
# only the modules below it. The graph below is the one place that says what each module may
# use: gabortrace_module() links it, and tools/check_module_deps.cmake fails the build (and the
# ModuleDependencies test) when a file includes a header it may not.
#
# gabortrace_module(NAME [USES modules...] [INCLUDES external include roots...]
#                   [PUBLIC_LIBS targets...] [PRIVATE_LIBS targets...])
# USES are the renderer modules (and `gabor`, the noise library) it may include, given in full
# (not just the direct ones: a module may include anything below it that it names here);
# INCLUDES are the third-party header roots its files may include.
set(GABORTRACE_MODULE_GRAPH "")
function(gabortrace_module name)
    cmake_parse_arguments(M "" "" "USES;INCLUDES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
    add_library(gabortrace_${name} ${sources})
    add_library(gabortrace::${name} ALIAS gabortrace_${name})
    target_include_directories(gabortrace_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    set(module_links "")
    foreach(dep ${M_USES})
        if(dep STREQUAL "gabor")
            list(APPEND module_links gabor::noise)
        else()
            list(APPEND module_links gabortrace_${dep})
        endif()
    endforeach()
    target_link_libraries(gabortrace_${name}
        PUBLIC glm::glm ${module_links} ${M_PUBLIC_LIBS}
        PRIVATE ${M_PRIVATE_LIBS} gabortrace_warnings)
    add_dependencies(gabortrace_${name} gabortrace_module_check)
    string(JOIN " " uses ${M_USES})
    string(JOIN " " includes ${M_INCLUDES})
    set(GABORTRACE_MODULE_GRAPH "${GABORTRACE_MODULE_GRAPH}${name}|${uses}|${includes}\n"
        PARENT_SCOPE)
endfunction()

# Bottom to top.
gabortrace_module(sampling)
gabortrace_module(texture  USES gabor INCLUDES fmt PRIVATE_LIBS fmt::fmt)
gabortrace_module(scene    USES texture gabor
                           INCLUDES tiny_gltf.h nlohmann fmt stb_image.h draco meshoptimizer.h
                           PRIVATE_LIBS TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json fmt::fmt
                                        PkgConfig::STB draco::draco_static
                                        meshoptimizer::meshoptimizer)
# Debian's libdraco.so exports a tinygltf of its own (its glTF reader), whose symbols would
# interpose on libtinygltf's in any program that lists libdraco first. The static archive keeps
# those in members nothing here pulls in, as long as TinyGLTF precedes it on the link line, as
# above.
gabortrace_module(geometry USES scene texture sampling gabor INCLUDES embree3 PUBLIC_LIBS embree)
gabortrace_module(shading  USES geometry scene texture sampling gabor INCLUDES OpenImageIO
                           PRIVATE_LIBS OpenImageIO::OpenImageIO)
gabortrace_module(render   USES shading geometry scene texture sampling gabor
                           INCLUDES OpenImageIO tbb fmt
                           PRIVATE_LIBS OpenImageIO::OpenImageIO TBB::tbb fmt::fmt)
gabortrace_module(output   USES render shading geometry scene texture sampling gabor
                           INCLUDES OpenImageIO OpenColorIO tbb fmt
                           PRIVATE_LIBS OpenImageIO::OpenImageIO OpenColorIO::OpenColorIO TBB::tbb
                                        fmt::fmt)
# Its headers speak JSON (manifests, results) and take a TBB arena (the plane's renders).
gabortrace_module(aliasing USES output render shading geometry scene texture sampling gabor
                           INCLUDES OpenImageIO nlohmann tbb fmt
                           PUBLIC_LIBS nlohmann_json::nlohmann_json TBB::tbb
                           PRIVATE_LIBS OpenImageIO::OpenImageIO fmt::fmt)
# The noise explorer (`gabortrace explore`): its HTTP server (the only module that sees
# cpp-httplib), JSON API, look-dev preview and the page, whose files are built into it.
gabortrace_module(explore  USES output render shading geometry scene texture sampling gabor
                           INCLUDES httplib.h nlohmann tbb fmt stb_image_write.h
                           PRIVATE_LIBS PkgConfig::HTTPLIB nlohmann_json::nlohmann_json TBB::tbb
                                        fmt::fmt)
# stb_image_write's header only: libstb.so comes through scene, which must list it before
# libdraco.a. Linked here too, it lands after the archive, and libdraco.a's own tinygltf (its
# tiny_gltf_utils member, which also defines stb) is pulled in to give libtinygltf.so its
# stbi_image_free, interposing on libtinygltf's Model (a crash in ~Model at every load).
target_include_directories(gabortrace_explore PRIVATE ${STB_INCLUDE_DIRS})
include(${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake)
gabortrace_embed_web_assets(gabortrace_explore ${CMAKE_CURRENT_SOURCE_DIR}/explore/web)
# The command sits on top and may use every module.
set(GABORTRACE_MODULE_GRAPH "${GABORTRACE_MODULE_GRAPH}cli|explore aliasing output render shading geometry scene texture sampling gabor|OpenImageIO nlohmann tbb fmt CLI\n")
# The noise library is pure: no renderer module, no renderer dependency.
set(GABORTRACE_MODULE_GRAPH "${GABORTRACE_MODULE_GRAPH}noise:${PROJECT_SOURCE_DIR}/noise|gabor|hwy fftw3.h\n")

target_compile_definitions(gabortrace_scene PUBLIC
    GABORTRACE_VERSION="${PROJECT_VERSION}"
    GABORTRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Files that define a file-local name another file of their module also defines (kExtension,
# finite, find, ...) compile alone in a unity build (CMAKE_UNITY_BUILD, used by the sanitized
# tree), one of each pair; the rest are merged.
set_source_files_properties(
    render/integrator.cpp scene/gltf_meshes.cpp scene/gltf_meshopt.cpp scene/gltf_variants.cpp
    scene/mesh_generation.cpp scene/noise_json.cpp scene/overlay.cpp
    PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# One target with every module, for programs that use the renderer as a whole (bench, tests).
add_library(gabortrace_renderer INTERFACE)
target_link_libraries(gabortrace_renderer INTERFACE gabortrace_aliasing gabortrace_explore)

file(WRITE ${PROJECT_BINARY_DIR}/module_graph.txt "${GABORTRACE_MODULE_GRAPH}")
set(GABORTRACE_MODULE_CHECK
    ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -DGRAPH=${PROJECT_BINARY_DIR}/module_graph.txt
    -P ${PROJECT_SOURCE_DIR}/cmake/check_module_deps.cmake CACHE INTERNAL "")
add_custom_target(gabortrace_module_check ALL COMMAND ${GABORTRACE_MODULE_CHECK}
    COMMENT "Checking the renderer's module dependencies" VERBATIM)

add_subdirectory(cli)
