# Warning flags shared by every target of the project (not applied to dependencies).
add_library(gabortrace_warnings INTERFACE)
target_compile_options(gabortrace_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-missing-field-initializers
    # GCC 12 reports false -Wrestrict positives inside libstdc++ string code.
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
