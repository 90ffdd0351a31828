# fluid_sph: weakly compressible SPH (paper §3). fluid_sph_lib holds the models, the solver and
# the run loop; main.cpp is a thin command line over it; the tests link the library.
add_library(fluid_sph_lib
  KernelRegistry.cpp
  FluidParams.cpp
  Geometry.cpp
  NeighbourList.cpp
  FluidSolver.cpp
  FluidCheckpoint.cpp
  HealthCheck.cpp
  FluidRun.cpp
  FluidOutput.cpp
  CoupledRun.cpp
  CaseCheck.cpp
  Gauges.cpp)
target_include_directories(fluid_sph_lib PUBLIC ${PROJECT_SOURCE_DIR})
# The neighbour loops vectorise only if sqrt need not set errno and a computed-then-selected
# value may be evaluated speculatively; neither changes a result bit. -ffp-contract=off: no
# fused multiply-add, and no reassociation (no -ffast-math), so every build, every clone
# below and -march=native give the same bits.
set(_fluid_fp_options
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno -fno-trapping-math -ffp-contract=off>)
target_compile_options(fluid_sph_lib PRIVATE ${_fluid_fp_options})
# The neighbour loops also compiled for AVX2, chosen at run time (GCC/Clang target_clones).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang"
   AND NOT SPHDEM_NATIVE)
  set(_clones_default ON)
else()
  set(_clones_default OFF)
endif()
option(SPHDEM_FLUID_CLONES "fluid_sph: AVX2 copies of the neighbour loops, picked at run time"
       ${_clones_default})
if(SPHDEM_FLUID_CLONES)
  target_compile_definitions(fluid_sph_lib PRIVATE SPHDEM_FLUID_CLONES)
endif()
target_link_libraries(fluid_sph_lib PUBLIC sphdem_common sphdem_case_participant OpenMP::OpenMP_CXX
                      PRIVATE ${HDF5_C_LIBRARIES})

# For tests/unit/fluid/PortableBuildTest.cpp only: the solver's core compiled a second time,
# without the clones and for the x86-64 baseline (the code a CPU without AVX2 runs), so that
# a test on an AVX2 machine can compare the bits of the two builds.
if(SPHDEM_BUILD_TESTS)
  add_library(fluid_sph_portable_core STATIC EXCLUDE_FROM_ALL
    KernelRegistry.cpp FluidParams.cpp Geometry.cpp NeighbourList.cpp FluidSolver.cpp)
  target_include_directories(fluid_sph_portable_core PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(fluid_sph_portable_core PRIVATE ${_fluid_fp_options})
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(fluid_sph_portable_core PRIVATE -march=x86-64 -mtune=generic)
  endif()
  target_link_libraries(fluid_sph_portable_core PUBLIC sphdem_common OpenMP::OpenMP_CXX)
endif()

add_executable(fluid_sph main.cpp)
target_link_libraries(fluid_sph PRIVATE fluid_sph_lib CLI11::CLI11)

add_executable(bench_fluid bench_fluid.cpp)
target_link_libraries(bench_fluid PRIVATE fluid_sph_lib CLI11::CLI11)
