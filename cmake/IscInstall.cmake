include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(DIRECTORY control hal drivers firmware
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isc
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/isc/config)
install(EXPORT iscTargets NAMESPACE isc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isc)
configure_package_config_file(cmake/iscConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/iscConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isc)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/iscConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/iscConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/iscConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isc)
