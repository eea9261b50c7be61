# isc::hal — small device interfaces on plain value types with SI units (header-only:
# interfaces and GoogleMock mocks in hal/mocks/; the simulated backends are drivers/sim/). The value
# types use the fixed-size Eigen types of control/math/types.hpp (header only, no link).
add_library(isc_hal INTERFACE)
add_library(isc::hal ALIAS isc_hal)
target_include_directories(isc_hal INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/isc>)
target_link_libraries(isc_hal INTERFACE Eigen3::Eigen)
target_compile_features(isc_hal INTERFACE cxx_std_20)
# Exported as isc::hal, the same name as the in-tree alias.
set_target_properties(isc_hal PROPERTIES EXPORT_NAME hal)
install(TARGETS isc_hal EXPORT iscTargets)
