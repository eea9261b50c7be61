# isc::drivers — implementations of the hal/ interfaces for real devices.
add_library(isc_drivers INTERFACE)
add_library(isc::drivers ALIAS isc_drivers)
target_link_libraries(isc_drivers INTERFACE isc::hal)
install(TARGETS isc_drivers EXPORT iscTargets)
