# SPH–DEM fluid–structure stack: fluid_sph, solid_dem and the coupler, each thin over a library.
cmake_minimum_required(VERSION 3.20)
# C is enabled because CMake's FindHDF5 probes with the C compiler.
project(sphdem_fsi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPHDEM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SPHDEM_NATIVE "Tune for this machine's CPU (-march=native)" OFF)
# scripts/sanitize.sh: the whole project under sanitizers, e.g. "address,undefined". Any
# finding aborts the program (no recovery), so a test that triggers one fails.
set(SPHDEM_SANITIZE "" CACHE STRING "Build everything with -fsanitize=<list> (empty: off)")
# scripts/fuzz.sh: libFuzzer targets in fuzz/ (clang only); everything is built with
# -fsanitize=fuzzer-no-link,address,undefined so the fuzzer sees coverage in our libraries.
option(SPHDEM_FUZZ "Build the libFuzzer targets (clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)  # GCC 12 false positives inside std::string
endif()
if(SPHDEM_NATIVE)
  add_compile_options(-march=native)
endif()
if(SPHDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SPHDEM_FUZZ needs clang (libFuzzer): CXX=clang++ CC=clang cmake ...")
  endif()
  if(NOT SPHDEM_SANITIZE)
    set(SPHDEM_SANITIZE "address,undefined")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SPHDEM_SANITIZE)
  add_compile_options(-fsanitize=${SPHDEM_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${SPHDEM_SANITIZE} -fno-sanitize-recover=all)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(cppzmq REQUIRED)
include(GNUInstallDirs)

add_subdirectory(common)
add_subdirectory(proto)
add_subdirectory(coupler)
add_subdirectory(solid_dem)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fluid_sph/CMakeLists.txt)
  add_subdirectory(fluid_sph)
endif()

if(SPHDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
# The Python participant: its protocol code generated at build time, and (with tests) its tests.
add_subdirectory(python)
if(SPHDEM_FUZZ)
  add_subdirectory(fuzz)
endif()
# cmake --install: the programs, and the participant library with a CMake package
# (find_package(sphdem_coupling)) for another code to link.
include(cmake/Install.cmake)
