# Builds the explorer's page into the binary, so `gabortrace explore` serves it offline from
# wherever the binary lives: every file of the web folder, plus three.js (build/three.module.min.js
# and its OrbitControls) when scripts/setup-node has installed it under <repo>/.node. Without
# three.js the page says its height view is unavailable; everything else works.
#
# gabortrace_embed_web_assets(TARGET WEB_DIR) adds the generated source to TARGET.
function(gabortrace_embed_web_assets target web_dir)
    file(GLOB web_files CONFIGURE_DEPENDS ${web_dir}/*)
    set(entries "")
    set(depends "")
    foreach(f ${web_files})
        get_filename_component(name ${f} NAME)
        list(APPEND entries "/${name}=${f}")
        list(APPEND depends ${f})
    endforeach()
    set(three ${PROJECT_SOURCE_DIR}/.node/node_modules/three)
    set(three_files build/three.module.min.js examples/jsm/controls/OrbitControls.js)
    foreach(f ${three_files})
        if(EXISTS ${three}/${f})
            get_filename_component(name ${f} NAME)
            list(APPEND entries "/three/${name}=${three}/${f}")
            list(APPEND depends ${three}/${f})
        else()
            message(STATUS "explore: ${three}/${f} not found (scripts/setup-node installs three.js);"
                           " the height view will be unavailable")
        endif()
    endforeach()
    set(out ${CMAKE_CURRENT_BINARY_DIR}/explore_web_assets.cpp)
    string(JOIN "|" entry_arg ${entries})
    add_custom_command(OUTPUT ${out}
        COMMAND ${CMAKE_COMMAND} "-DENTRIES=${entry_arg}" -DOUT=${out}
                -P ${PROJECT_SOURCE_DIR}/cmake/embed_files_script.cmake
        DEPENDS ${depends} ${PROJECT_SOURCE_DIR}/cmake/embed_files_script.cmake
        COMMENT "Embedding the explorer's page" VERBATIM)
    target_sources(${target} PRIVATE ${out})
endfunction()
