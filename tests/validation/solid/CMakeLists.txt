add_executable(test_solid_validation CantileverReducedTest.cpp)
target_link_libraries(test_solid_validation PRIVATE solid_dem_lib GTest::gtest_main)
gtest_discover_tests(test_solid_validation WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     PROPERTIES TIMEOUT 120)
