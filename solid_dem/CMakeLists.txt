# solid_dem_lib: the bonded DEM solid (data, models, packing, solver, output); solid_dem is a
# thin main over it; bench_solid times a large bonded plate.
add_library(solid_dem_lib
  config/SolidConfig.cpp
  geometry/HexPacking.cpp
  solver/Solver.cpp
  solver/SolverCheckpoint.cpp
  solver/StandaloneRun.cpp
  output/SolidWriter.cpp
  output/SolidOutputSpec.cpp
  coupled/CoupledRun.cpp
  CaseCheck.cpp)
target_link_libraries(solid_dem_lib PUBLIC sphdem_common sphdem_case_participant OpenMP::OpenMP_CXX
                      spdlog::spdlog)

add_executable(solid_dem main.cpp)
target_link_libraries(solid_dem PRIVATE solid_dem_lib CLI11::CLI11)

add_executable(bench_solid bench/BenchSolid.cpp)
target_link_libraries(bench_solid PRIVATE solid_dem_lib CLI11::CLI11)
