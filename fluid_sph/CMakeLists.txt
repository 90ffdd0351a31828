# fluid_sph: weakly compressible SPH (paper §3). fluid_sph_lib holds the models, the solver and
# the run loop; main.cpp is a thin command line over it; the tests link the library.
add_library(fluid_sph_lib
  KernelRegistry.cpp
  FluidParams.cpp
  Geometry.cpp
  NeighbourList.cpp
  FluidSolver.cpp
  FluidCheckpoint.cpp
  FluidRun.cpp
  CoupledRun.cpp)
target_include_directories(fluid_sph_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fluid_sph_lib PUBLIC sphdem_common sphdem_case_participant OpenMP::OpenMP_CXX
                      PRIVATE ${HDF5_C_LIBRARIES})

add_executable(fluid_sph main.cpp)
target_link_libraries(fluid_sph PRIVATE fluid_sph_lib CLI11::CLI11)

add_executable(bench_fluid bench_fluid.cpp)
target_link_libraries(bench_fluid PRIVATE fluid_sph_lib CLI11::CLI11)
