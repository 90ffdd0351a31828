# libFuzzer targets (SPHDEM_FUZZ=ON, clang): run by scripts/fuzz.sh with a seed corpus made
# from configs/ and real protocol messages (fuzz/make_seeds.py).
#   fuzz_envelope: a frame through decodeEnvelope() and the InterfaceState / InterfaceForces /
#                  Welcome checks the coupler and the participants run.
#   fuzz_config:   a case file through the coupler's, solid_dem's and fluid_sph's schemas.
add_executable(fuzz_envelope fuzz_envelope.cpp)
target_link_libraries(fuzz_envelope PRIVATE sphdem_participant)
target_link_options(fuzz_envelope PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE sphdem_common solid_dem_lib fluid_sph_lib)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)
