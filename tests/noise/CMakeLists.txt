# Tests of the noise library: every *_test.cpp here joins one executable.
file(GLOB noise_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(noise_tests)
    gabortrace_add_gtest(noise_tests SOURCES ${noise_tests} LIBS gabor::noise LABELS noise)
    # Its files share many file-local helper names (kPi, kField, jacobian): no unity build.
    set_target_properties(noise_tests PROPERTIES UNITY_BUILD OFF)
endif()
