# Tests of the renderer library: every *_test.cpp here joins one executable.
file(GLOB renderer_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(renderer_tests)
    gabortrace_add_gtest(renderer_tests SOURCES ${renderer_tests} LIBS gabortrace_renderer
                         LABELS renderer)
    target_compile_definitions(renderer_tests PRIVATE
        GABORTRACE_SHARED_DIR="${GABORTRACE_SHARED_DIR}")
endif()
