# The installed tree: cmake --install, find_package(sphdem_coupling) from a consumer built
# against it, and that consumer coupled through the installed coupler (test_install.sh).
add_test(NAME install.consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR} "${SPHDEM_SANITIZE}")
set_tests_properties(install.consumer PROPERTIES TIMEOUT 300 LABELS install)
