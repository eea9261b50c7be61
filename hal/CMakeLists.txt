# isc::hal — small device interfaces on plain value types with SI units.
add_library(isc_hal INTERFACE)
add_library(isc::hal ALIAS isc_hal)
target_include_directories(isc_hal INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/isc>)
target_link_libraries(isc_hal INTERFACE Eigen3::Eigen)
target_compile_features(isc_hal INTERFACE cxx_std_20)
install(TARGETS isc_hal EXPORT iscTargets)
