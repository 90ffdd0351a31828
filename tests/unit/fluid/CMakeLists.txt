add_executable(test_fluid KernelTest.cpp EosTest.cpp PairForceTest.cpp ConfigTest.cpp
                          CheckpointTest.cpp ResortTest.cpp NeighbourListTest.cpp StepPathTest.cpp
                          ThreadCountTest.cpp)
target_link_libraries(test_fluid PRIVATE fluid_sph_lib GTest::gtest_main)
if(SPHDEM_FLUID_CLONES)  # NeighbourListTest: the AVX2 list test is compiled in
  target_compile_definitions(test_fluid PRIVATE SPHDEM_FLUID_CLONES)
endif()
gtest_discover_tests(test_fluid WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
