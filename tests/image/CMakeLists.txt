# Image-difference tests (DESIGN.md section 7): each renders a small image with the
# `gabortrace` command and compares its beauty with a reference under tests/reference/
# using idiff. GABORTRACE_UPDATE_REFERENCES=1 ctest -L image regenerates the references;
# a failing test keeps its difference image in ${CMAKE_CURRENT_BINARY_DIR}/image_tests.
find_program(GABORTRACE_OIIOTOOL oiiotool REQUIRED)
set(GABORTRACE_REFERENCE_DIR "${PROJECT_SOURCE_DIR}/tests/reference")

# gabortrace_add_image_test(NAME
#     [REQUIRES file]                    skip (CTest SKIP_RETURN_CODE) when it is absent
#     [FAIL f] [FAILPERCENT p] [HARDFAIL h] [WARN w]   idiff thresholds
#     ARGS render arguments...)
function(gabortrace_add_image_test name)
    cmake_parse_arguments(T "" "REQUIRES;FAIL;FAILPERCENT;HARDFAIL;WARN" "ARGS" ${ARGN})
    # Defaults between OSL's (0.004 / 0.02% / 0.01) and Cycles' (0.016 / 1%): the renderer
    # is deterministic, so identical code matches exactly, and these leave room only for
    # floating-point differences between compilers and Embree's SIMD paths.
    foreach(opt FAIL:0.02 FAILPERCENT:1 HARDFAIL:0.5 WARN:0.004)
        string(REPLACE ":" ";" kv ${opt})
        list(GET kv 0 k)
        list(GET kv 1 v)
        if(NOT DEFINED T_${k})
            set(T_${k} ${v})
        endif()
    endforeach()
    add_test(NAME ${name}
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/image_diff.sh ${name} $<TARGET_FILE:gabortrace>
                ${GABORTRACE_IDIFF} ${GABORTRACE_OIIOTOOL}
                ${GABORTRACE_REFERENCE_DIR}/${name}.exr ${CMAKE_CURRENT_BINARY_DIR}/image_tests
                "${T_REQUIRES}" ${T_FAIL} ${T_FAILPERCENT} ${T_HARDFAIL} ${T_WARN} -- ${T_ARGS})
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS "renderer;image")
endfunction()

set(_assets "${GABORTRACE_SHARED_DIR}/assets/gltf")
gabortrace_add_image_test(ImageDefaultScene
    ARGS --res 96 54 --spp 16 --threads 2)
# The default scene's noise-textured ground in the albedo view (no lighting noise), one sample
# per pixel, with and without the analytic texture filter.
gabortrace_add_image_test(ImageDefaultNoiseFiltered
    ARGS --res 96 54 --spp 1 --integrator albedo --texture-filter analytic --threads 2)
gabortrace_add_image_test(ImageDefaultNoiseUnfiltered
    ARGS --res 96 54 --spp 1 --integrator albedo --texture-filter none --threads 2)
gabortrace_add_image_test(ImageFurnaceSpheres
    ARGS ${PROJECT_SOURCE_DIR}/tests/scenes/furnace_spheres.gltf
         --env ${PROJECT_SOURCE_DIR}/tests/scenes/white.hdr --res 64 48 --spp 16)
gabortrace_add_image_test(ImageBox REQUIRES ${_assets}/Box.gltf
    ARGS ${_assets}/Box.gltf --res 64 48 --spp 16)
gabortrace_add_image_test(ImageBoxTextured REQUIRES ${_assets}/BoxTextured.gltf
    ARGS ${_assets}/BoxTextured.gltf --res 64 48 --spp 16)
gabortrace_add_image_test(ImageTextureCoordinateTest REQUIRES ${_assets}/TextureCoordinateTest.gltf
    ARGS ${_assets}/TextureCoordinateTest.gltf --res 64 64 --spp 16 --integrator albedo)
# KHR_materials_ior and _specular (top row) and KHR_materials_clearcoat (bottom row) on spheres
# under a sun and the sky (tests/scenes/make_test_scenes.py says which is which).
gabortrace_add_image_test(ImageMaterialLayers
    ARGS ${PROJECT_SOURCE_DIR}/tests/scenes/material_layers.gltf
         --env ${PROJECT_SOURCE_DIR}/scenes/sky.hdr --res 96 48 --spp 16 --threads 2)
# KHR_materials_transmission thin and with KHR_materials_volume (refracting, absorbing, half
# transmissive) on spheres in front of coloured bars (tests/scenes/make_test_scenes.py).
gabortrace_add_image_test(ImageGlass
    ARGS ${PROJECT_SOURCE_DIR}/tests/scenes/glass.gltf
         --env ${PROJECT_SOURCE_DIR}/scenes/sky.hdr --res 100 40 --spp 16 --threads 2)
# KHR_materials_sheen on spheres lit from behind (tests/scenes/make_test_scenes.py).
gabortrace_add_image_test(ImageSheen
    ARGS ${PROJECT_SOURCE_DIR}/tests/scenes/sheen.gltf
         --env ${PROJECT_SOURCE_DIR}/scenes/sky.hdr --res 100 40 --spp 16 --threads 2)
# KHR_materials_iridescence on spheres under a sun (tests/scenes/make_test_scenes.py).
gabortrace_add_image_test(ImageIridescence
    ARGS ${PROJECT_SOURCE_DIR}/tests/scenes/iridescence.gltf
         --env ${PROJECT_SOURCE_DIR}/scenes/sky.hdr --res 100 40 --spp 16 --threads 2)
# Uv noise (left) against surface and sliced noise on meshes without uv (right), filtered.
gabortrace_add_image_test(ImageSurfaceNoiseScene
    ARGS ${PROJECT_SOURCE_DIR}/scenes/surface-noise.gltf --res 64 48 --spp 16 --threads 2)

# The project's own glTF files must pass the Khronos glTF-Validator (DESIGN.md section 7).
# It needs node and the npm package gltf-validator on NODE_PATH; without them it skips.
find_program(GABORTRACE_NODE node)
if(GABORTRACE_NODE)
    add_test(NAME GltfValidatorProjectScenes
        COMMAND ${GABORTRACE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate_gltf.js
                ${PROJECT_SOURCE_DIR}/scenes/default.gltf
                ${PROJECT_SOURCE_DIR}/scenes/noise-example.gltf
                ${PROJECT_SOURCE_DIR}/scenes/surface-noise.gltf
                ${PROJECT_SOURCE_DIR}/tests/scenes/furnace_spheres.gltf
                ${PROJECT_SOURCE_DIR}/tests/scenes/material_layers.gltf
                ${PROJECT_SOURCE_DIR}/tests/scenes/glass.gltf
                ${PROJECT_SOURCE_DIR}/tests/scenes/iridescence.gltf
                ${PROJECT_SOURCE_DIR}/tests/scenes/sheen.gltf
                ${PROJECT_SOURCE_DIR}/tests/scenes/double_sided.gltf
                ${PROJECT_SOURCE_DIR}/tests/scenes/skinned_bar.gltf
                ${PROJECT_SOURCE_DIR}/tests/scenes/morph_quad.gltf
                ${PROJECT_SOURCE_DIR}/tests/scenes/animated_nodes.gltf
                ${PROJECT_SOURCE_DIR}/tests/scenes/quantized_quad.gltf
                ${PROJECT_SOURCE_DIR}/tests/scenes/variants.gltf)
    set_tests_properties(GltfValidatorProjectScenes PROPERTIES SKIP_RETURN_CODE 77
                         LABELS "renderer")
endif()
