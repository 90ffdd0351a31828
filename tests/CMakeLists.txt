# Test tiers mirror the source tree: unit/<module>, integration (real processes), validation
# (reduced physics cases with stated tolerances). Each folder lists its own tests.
foreach(dir unit/common unit/solid unit/fluid unit/coupler integration validation/solid
            validation/fluid validation/coupled validation/harness hostile
            install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
# Smoke tests of the benchmark binaries (the benchmark itself: scripts/bench.sh).
add_subdirectory(bench)
