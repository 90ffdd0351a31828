# sphdem_common: what the three programs share — case-file schema, HDF5/XDMF output, cell lists,
# logging, progress, errors.
add_library(sphdem_common
  config/Schema.cpp
  config/CaseFile.cpp
  config/CaseSettings.cpp
  config/CouplingSettings.cpp
  config/RunDirectory.cpp
  config/RunLock.cpp
  checkpoint/StateArchive.cpp
  output/SeriesWriter.cpp
  output/FrameWriter.cpp
  output/OutputSpec.cpp
  Progress.cpp
  Log.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/Version.cpp)
target_include_directories(sphdem_common PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(sphdem_common
  PUBLIC tomlplusplus::tomlplusplus spdlog::spdlog OpenMP::OpenMP_CXX
  PRIVATE ${HDF5_C_LIBRARIES})

# Version.cpp: the project's version and the checkout's git commit, rewritten at every build
# (cmake/WriteVersion.cmake leaves the file alone when nothing changed).
add_custom_target(sphdem_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/Version.cpp -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/Version.cpp
  COMMENT "Version: ${PROJECT_VERSION} and the git commit"
  VERBATIM)
add_dependencies(sphdem_common sphdem_version_source)
