add_executable(test_fluid KernelTest.cpp EosTest.cpp PairForceTest.cpp ConfigTest.cpp
                          CheckpointTest.cpp ResortTest.cpp)
target_link_libraries(test_fluid PRIVATE fluid_sph_lib GTest::gtest_main)
gtest_discover_tests(test_fluid WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
