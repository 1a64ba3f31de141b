# The Python side of `gabortrace compare` (experiments/): its pytest suite (label "python")
# and the report opened in headless chromium (label "browser"). Both run with the Python of
# <repo>/.venv (scripts/setup-python) and are reported as skipped, with the reason, when the
# venv cannot be made or chromium is missing.
set(_gabortrace_pytest "${CMAKE_CURRENT_SOURCE_DIR}/run-pytest")

add_test(NAME experiments_python COMMAND "${_gabortrace_pytest}" python)
# The farm's tests (test_farm.py) run the built binary on a LocalCluster.
set_tests_properties(experiments_python PROPERTIES
    LABELS python SKIP_RETURN_CODE 77 TIMEOUT 900
    ENVIRONMENT "GABORTRACE_EXE=$<TARGET_FILE:gabortrace>")

add_test(NAME experiments_browser COMMAND "${_gabortrace_pytest}" browser)
# The explorer's test (test_explore_browser.py) starts the built binary's server.
set_tests_properties(experiments_browser PROPERTIES
    LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 600
    ENVIRONMENT "GABORTRACE_EXE=$<TARGET_FILE:gabortrace>")

# The shipped experiments at publication settings (experiments/run-all): label "heavy", which
# CI leaves out (scripts/test runs ctest --label-exclude heavy).
add_test(NAME experiments_run_all
    COMMAND "${PROJECT_SOURCE_DIR}/experiments/run-all" --out "${PROJECT_BINARY_DIR}/experiments")
set_tests_properties(experiments_run_all PROPERTIES LABELS heavy TIMEOUT 10800
    ENVIRONMENT "GABORTRACE_EXE=$<TARGET_FILE:gabortrace>;GABORTRACE_SHARED_DIR=${GABORTRACE_SHARED_DIR}")
