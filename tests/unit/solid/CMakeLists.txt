add_executable(test_solid BondLawTest.cpp ContactLawTest.cpp LeapfrogTest.cpp HexPackingTest.cpp
                          SolidConfigTest.cpp SolidOutputTest.cpp DeterminismTest.cpp
                          CouplingApiTest.cpp InterfaceLayersTest.cpp CheckpointTest.cpp
                          WindowRedoTest.cpp)
target_link_libraries(test_solid PRIVATE solid_dem_lib GTest::gtest_main)
gtest_discover_tests(test_solid WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
