# sphdem_common: what the three programs share — case-file schema, HDF5/XDMF output, cell lists,
# logging, progress, errors.
add_library(sphdem_common
  config/Schema.cpp
  config/CaseFile.cpp
  config/CaseSettings.cpp
  config/CouplingSettings.cpp
  checkpoint/StateArchive.cpp
  output/SeriesWriter.cpp
  output/FrameWriter.cpp
  Progress.cpp
  Log.cpp)
target_include_directories(sphdem_common PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(sphdem_common
  PUBLIC tomlplusplus::tomlplusplus spdlog::spdlog OpenMP::OpenMP_CXX
  PRIVATE ${HDF5_C_LIBRARIES})
