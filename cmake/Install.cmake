# What `cmake --install BUILD [--prefix DIR]` puts where:
#   bin/                         coupler, fluid_sph, solid_dem
#   lib/                         the participant library and its protocol code (static)
#   include/sphdem_coupling/     Participant.hpp and the headers it needs, coupling.pb.h
#   lib/cmake/sphdem_coupling/   the package: find_package(sphdem_coupling) gives the target
#                                sphdem_coupling::participant
#   share/sphdem_coupling/       proto/coupling.proto and its README (the protocol), the configs
#   share/doc/sphdem_fsi/        README, LICENSE, CHANGELOG, CITATION
# tests/install/ builds a small participant against the installed tree and couples it.
include(CMakePackageConfigHelpers)

set(SPHDEM_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sphdem_coupling)

install(TARGETS coupler solid_dem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET fluid_sph)
  install(TARGETS fluid_sph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

set_target_properties(sphdem_participant PROPERTIES EXPORT_NAME participant)
set_target_properties(sphdem_proto PROPERTIES EXPORT_NAME proto)
install(TARGETS sphdem_participant sphdem_proto EXPORT sphdem_couplingTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES
          ${PROJECT_SOURCE_DIR}/coupler/participant/Participant.hpp
          ${PROJECT_SOURCE_DIR}/coupler/participant/InterfaceData.hpp
          ${PROJECT_SOURCE_DIR}/coupler/participant/Protocol.hpp
          ${PROJECT_SOURCE_DIR}/coupler/participant/Channel.hpp
          ${PROJECT_SOURCE_DIR}/coupler/participant/InterfaceWire.hpp
          ${PROJECT_SOURCE_DIR}/coupler/participant/Messages.hpp
          ${PROJECT_BINARY_DIR}/proto/coupling.pb.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sphdem_coupling)
install(EXPORT sphdem_couplingTargets NAMESPACE sphdem_coupling::
        DESTINATION ${SPHDEM_PACKAGE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sphdem_couplingConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sphdem_couplingConfig.cmake INSTALL_DESTINATION ${SPHDEM_PACKAGE_DIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sphdem_couplingConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sphdem_couplingConfig.cmake
              ${PROJECT_BINARY_DIR}/sphdem_couplingConfigVersion.cmake
        DESTINATION ${SPHDEM_PACKAGE_DIR})

install(FILES ${PROJECT_SOURCE_DIR}/proto/coupling.proto ${PROJECT_SOURCE_DIR}/proto/README.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sphdem_coupling/proto)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sphdem_coupling/configs
        FILES_MATCHING PATTERN "*.toml")
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE
              ${PROJECT_SOURCE_DIR}/CHANGELOG.md ${PROJECT_SOURCE_DIR}/CITATION.cff
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
