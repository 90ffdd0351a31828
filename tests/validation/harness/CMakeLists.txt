# The validation harness (scripts/validate_all.py): its tolerance rules, case-file edits and
# regression messages (seconds); the documents generated from validation/results_full.json
# (VALIDATION.md and the README's table, never typed by hand); and the regression check
# failing on a perturbed physical parameter while the same case unperturbed passes (the quick
# elastic gate, twice: ~30 s).
set(harness_env
    "SPHDEM_BUILD=${PROJECT_BINARY_DIR}"
    "PYTHONPATH=${PROJECT_SOURCE_DIR}/scripts"
    "PYTHONDONTWRITEBYTECODE=1")
foreach(suite test_harness_units test_baseline test_docs test_regression_check)
  add_test(NAME validation.harness.${suite}
           COMMAND /usr/bin/python3 -m unittest -v ${suite}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(validation.harness.${suite} PROPERTIES ENVIRONMENT "${harness_env}"
                       TIMEOUT 300 LABELS validation)
endforeach()
