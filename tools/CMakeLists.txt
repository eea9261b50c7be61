# Command-line tools integrators use offline and on the cell.
add_library(isc_kin_cli STATIC kin/kin_cli.cpp)
target_link_libraries(isc_kin_cli PUBLIC isc::firmware PRIVATE isc_warnings)
target_include_directories(isc_kin_cli PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)

add_executable(isc-kin kin/main.cpp)
target_link_libraries(isc-kin PRIVATE isc_kin_cli isc_warnings)
install(TARGETS isc-kin)
