# The Python side of `gabortrace compare` (experiments/): its pytest suite (label "python")
# and the report opened in headless chromium (label "browser"). Both run with the Python of
# <repo>/.venv (scripts/setup-python) and are reported as skipped, with the reason, when the
# venv cannot be made or chromium is missing.
set(_gabortrace_pytest "${CMAKE_CURRENT_SOURCE_DIR}/run-pytest")

add_test(NAME experiments_python COMMAND "${_gabortrace_pytest}" python)
set_tests_properties(experiments_python PROPERTIES
    LABELS python SKIP_RETURN_CODE 77 TIMEOUT 900)

add_test(NAME experiments_browser COMMAND "${_gabortrace_pytest}" browser)
set_tests_properties(experiments_browser PROPERTIES
    LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 600)
