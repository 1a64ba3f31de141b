# The render loop on several threads (label "threads"): a small executable of its own so that
# scripts/test's ThreadSanitizer tree builds only it and the modules it links (render and
# below), not the whole suite.
file(GLOB threads_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
gabortrace_add_gtest(threads_tests SOURCES ${threads_tests}
                     LIBS gabortrace_render gabortrace_test_support LABELS renderer threads)
