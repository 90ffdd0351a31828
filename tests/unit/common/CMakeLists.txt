add_executable(test_common SchemaTest.cpp FrameWriterTest.cpp CellGridTest.cpp CheckpointTest.cpp
               RunLockTest.cpp)
target_link_libraries(test_common PRIVATE sphdem_common GTest::gtest_main ${HDF5_C_LIBRARIES})
gtest_discover_tests(test_common WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
