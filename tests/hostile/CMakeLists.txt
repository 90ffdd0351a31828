# Hostile input and endpoint/file faults: the real coupler, fluid_sph and solid_dem against raw
# ZeroMQ peers that send malformed, truncated, oversized, out-of-order, wrong-version and
# non-finite messages, and against ports in use, stale ipc files, unwritable run directories and
# missing case files. Each test asserts the message text and the exit status (not a signal).
set(hostile_env
    "SPHDEM_BUILD=${PROJECT_BINARY_DIR}"
    "SPHDEM_PROTO_PYTHON=${PROJECT_BINARY_DIR}/python/generated"
    "PYTHONPATH=${PROJECT_SOURCE_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}"
    "PYTHONDONTWRITEBYTECODE=1")
foreach(suite test_coupler test_participants test_endpoints)
  add_test(NAME hostile.${suite}
           COMMAND /usr/bin/python3 -m unittest -v ${suite}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(hostile.${suite} PROPERTIES ENVIRONMENT "${hostile_env}" TIMEOUT 400
                       LABELS hostile)
endforeach()
