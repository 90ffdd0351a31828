add_executable(test_fluid_validation HydrostaticColumnTest.cpp)
target_link_libraries(test_fluid_validation PRIVATE fluid_sph_lib GTest::gtest_main)
gtest_discover_tests(test_fluid_validation WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     PROPERTIES TIMEOUT 120 ENVIRONMENT "GOMP_SPINCOUNT=3000")  # see unit/fluid
