# isc::control — the mathematics of the paper: kinematics, trajectories, costs,
# corrector, cues and passivity. Links Eigen (and libccd for collision) only:
# it knows nothing of devices, sockets or threads.
find_package(ccd REQUIRED)

add_library(isc_control)
add_library(isc::control ALIAS isc_control)

# Each subfolder owns its source list, so parallel work on two subfolders never
# edits the same file.
file(GLOB isc_control_lists CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/sources.cmake")
foreach(list IN LISTS isc_control_lists)
  include("${list}")
endforeach()

target_include_directories(isc_control PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/isc>)
target_link_libraries(isc_control PUBLIC Eigen3::Eigen PRIVATE ccd isc_warnings)
target_compile_features(isc_control PUBLIC cxx_std_20)
set_target_properties(isc_control PROPERTIES OUTPUT_NAME isc_control EXPORT_NAME control POSITION_INDEPENDENT_CODE ON)
if(ISC_CPU)
  # Eigen's fixed-size types are aligned for the vector width -march enables: code that
  # uses the library must be compiled for the same level, so the option travels with it.
  target_compile_options(isc_control INTERFACE -march=${ISC_CPU})
endif()
install(TARGETS isc_control EXPORT iscTargets)
