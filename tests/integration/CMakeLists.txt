# Integration: the three real processes, through the launch script.
add_test(NAME integration.coupled_stack
         COMMAND /usr/bin/python3 -m unittest -v test_coupled_stack
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(integration.coupled_stack PROPERTIES
  ENVIRONMENT "SPHDEM_BUILD=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 400 LABELS integration)

# Replay: the solid (and the fluid) rerun alone against `coupler --replay`, bitwise.
add_test(NAME integration.replay
         COMMAND /usr/bin/python3 -m unittest -v test_replay
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(integration.replay PROPERTIES
  ENVIRONMENT "SPHDEM_BUILD=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 120 LABELS integration)

# Faults: kill -9 of each process (the others stop within the deadline, files read back), and a
# checkpointed run killed and restarted, bitwise equal to an uninterrupted one.
add_test(NAME integration.faults
         COMMAND /usr/bin/python3 -m unittest -v test_faults
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(integration.faults PROPERTIES
  ENVIRONMENT "SPHDEM_BUILD=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 400 LABELS integration)

# Numerical blow-up: the step, particle, position and quantity named; the last frame written.
add_test(NAME integration.blowup
         COMMAND /usr/bin/python3 -m unittest -v test_blowup
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(integration.blowup PROPERTIES
  ENVIRONMENT "SPHDEM_BUILD=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300 LABELS integration)

# Command lines: --help of every program and script, --version of every program, exit 2 for a
# wrong command line.
add_test(NAME integration.command_lines
         COMMAND /usr/bin/python3 -m unittest -v test_command_lines
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(integration.command_lines PROPERTIES
  ENVIRONMENT "SPHDEM_BUILD=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300 LABELS integration)

# Output files: XDMF cells, blocks and units; the output reference covers every dataset; data
# written once; compression; the same frame times on both sides of a coupled run.
add_test(NAME integration.output_files
         COMMAND /usr/bin/python3 -m unittest -v test_output_files
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(integration.output_files PROPERTIES
  ENVIRONMENT "SPHDEM_BUILD=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300 LABELS integration)

# ParaView itself (pvbatch, under xvfb-run without a display) opens a coupled run and
# scripts/render.py renders it. Skipped, saying so, where ParaView is not installed
# (scripts/install_deps.sh --with-paraview).
add_test(NAME integration.paraview
         COMMAND /usr/bin/python3 -m unittest -v test_paraview
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(integration.paraview PROPERTIES
  ENVIRONMENT "SPHDEM_BUILD=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1"
  SKIP_REGULAR_EXPRESSION "SKIPPED: ParaView is not installed|SKIPPED: no display"
  TIMEOUT 400 LABELS integration)

# Gauges of a standalone run (a still tank): gauges.h5 and CSV with units, the probe against
# rho g (H - y), the level against H, the plot command. (Coupled: integration.coupled_stack.)
add_test(NAME integration.gauges
         COMMAND /usr/bin/python3 -m unittest -v test_gauges
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(integration.gauges PROPERTIES
  ENVIRONMENT "SPHDEM_BUILD=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 120 LABELS integration)

# Attacks on a run directory and on the launch script (issue 16): two stacks on one --out, a
# lone program into a live directory, SIGHUP/SIGTERM to the script, a reader that goes away, a
# frozen coupler.
add_test(NAME integration.attacks
         COMMAND /usr/bin/python3 -m unittest -v test_attacks
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(integration.attacks PROPERTIES
  ENVIRONMENT "SPHDEM_BUILD=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300 LABELS "integration;faults")
