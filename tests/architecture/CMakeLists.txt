# The renderer's module graph (renderer/CMakeLists.txt, docs/architecture.md) checked as a test,
# and the checker itself shown to refuse a file that breaks a graph (a fixture whose module
# "low" includes a header of "high" and a third-party library it does not name).
add_test(NAME ModuleDependencies COMMAND ${GABORTRACE_MODULE_CHECK})
set_tests_properties(ModuleDependencies PROPERTIES LABELS architecture
                     PASS_REGULAR_EXPRESSION "files follow the graph")
set(fixture ${CMAKE_CURRENT_SOURCE_DIR}/fixture)
add_test(NAME ModuleDependenciesCheckerRefusesUpwardInclude
    COMMAND ${CMAKE_COMMAND} -DROOT=${fixture} -DGRAPH=${fixture}/graph.txt
            -P ${PROJECT_SOURCE_DIR}/cmake/check_module_deps.cmake)
set_tests_properties(ModuleDependenciesCheckerRefusesUpwardInclude PROPERTIES
    LABELS architecture
    PASS_REGULAR_EXPRESSION "2 include\\(s\\) break the graph.*low/low.h: includes OpenImageIO/imageio.h: module low may not include OpenImageIO.*low/low.h: includes high/high.h: module low may not use high")
