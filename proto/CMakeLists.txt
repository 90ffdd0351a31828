# sphdem_proto: C++ code generated from the wire protocol (coupling.proto).
protobuf_generate_cpp(PROTO_SRCS PROTO_HDRS coupling.proto)
add_library(sphdem_proto ${PROTO_SRCS} ${PROTO_HDRS})
target_include_directories(sphdem_proto PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sphdem_coupling>)
target_link_libraries(sphdem_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to warn about.
target_compile_options(sphdem_proto PRIVATE -w)
