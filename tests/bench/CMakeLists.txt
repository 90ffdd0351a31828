# Smoke tests of the benchmark binaries at tiny sizes (seconds): they run, and their JSON parses
# and holds what scripts/bench.sh reads. The benchmark itself (minutes) is scripts/bench.sh.
add_test(NAME bench.smoke
         COMMAND /usr/bin/python3 -m unittest -v test_bench_smoke
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(bench.smoke PROPERTIES
  ENVIRONMENT "BENCH_EXCHANGE=$<TARGET_FILE:bench_exchange>;BENCH_SOLID=$<TARGET_FILE:bench_solid>;BENCH_FLUID=$<TARGET_FILE:bench_fluid>;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 120 LABELS bench)
