add_executable(test_fluid KernelTest.cpp EosTest.cpp PairForceTest.cpp ConfigTest.cpp
                          CheckpointTest.cpp ResortTest.cpp NeighbourListTest.cpp StepPathTest.cpp
                          ThreadCountTest.cpp PortableBuildTest.cpp ViscosityMorrisTest.cpp
                          XsphTest.cpp AntiClumpTest.cpp ShepardDensityTest.cpp
                          BoundaryPressureTest.cpp)
target_link_libraries(test_fluid PRIVATE fluid_sph_lib GTest::gtest_main)
if(SPHDEM_FLUID_CLONES)  # NeighbourListTest: the AVX2 list test is compiled in
  target_compile_definitions(test_fluid PRIVATE SPHDEM_FLUID_CLONES)
endif()
# PortableBuildTest runs this program (the same cases on the portable build of the solver,
# fluid_sph/CMakeLists.txt) and compares its hashes with those of the default build.
add_executable(fluid_case_hash_portable FluidCaseHash.cpp)
target_link_libraries(fluid_case_hash_portable PRIVATE fluid_sph_portable_core)
add_dependencies(test_fluid fluid_case_hash_portable)
target_compile_definitions(test_fluid PRIVATE
  SPHDEM_PORTABLE_CASE_HASH="$<TARGET_FILE:fluid_case_hash_portable>")
gtest_discover_tests(test_fluid WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
