# isc::firmware — owns the loop: reads the HAL, runs one control step, writes the
# HAL. Also owns configuration loading (start-up only; may throw).
add_library(isc_firmware
  config/config_error.cpp
  config/toml_reader.cpp
  config/robot_config.cpp
  config/system_config.cpp
  config/system_parameters.cpp
  config/config_reference.cpp
  controller/joint_command.cpp
  controller/shared_controller.cpp
  loop/phase_timer.cpp
  loop/firmware_loop.cpp
  runtime/realtime.cpp
  runtime/periodic_runner.cpp
  runtime/provenance.cpp
  runtime/housekeeper.cpp
  safety/safety_supervisor.cpp
  safety/stop_sequence.cpp
  telemetry/telemetry_record.cpp
  telemetry/telemetry_ring.cpp)
add_library(isc::firmware ALIAS isc_firmware)
isc_embed_text(isc_firmware default_robot_config "${PROJECT_SOURCE_DIR}/config/robot/viper850.toml")
isc_embed_text(isc_firmware default_system_config "${PROJECT_SOURCE_DIR}/config/sim.toml")
target_include_directories(isc_firmware PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/isc>)
target_link_libraries(isc_firmware PUBLIC isc::control isc::hal isc_build_info tomlplusplus::tomlplusplus
                                   PRIVATE PkgConfig::SODIUM PkgConfig::SYSTEMD Threads::Threads isc_warnings)
set_target_properties(isc_firmware PROPERTIES EXPORT_NAME firmware)
# [hardware.haptic] backend = "virtuose_api" is accepted only by a build that has it.
if(ISC_HAVE_VIRTUOSE_API)
  target_compile_definitions(isc_firmware PRIVATE ISC_HAVE_VIRTUOSE_API=1)
endif()
install(TARGETS isc_firmware EXPORT iscTargets)

# The simulated cell as a system config describes it: for the composition roots that run
# one (isc-firmware with hal = "sim", isc-sim, isc-audit, the tests and benchmarks).
add_library(isc_firmware_sim STATIC sim_setup.cpp simulated_loop.cpp)
target_link_libraries(isc_firmware_sim PUBLIC isc::firmware isc::sim PRIVATE isc_warnings)

# The composition root: the only place that links the real drivers.
option(ISC_WITH_SIM "isc-firmware can run the simulated cell (hal = \"sim\"); OFF for a cell-only build" ON)
add_executable(isc-firmware main.cpp device_set.cpp hardware_devices.cpp)
target_link_libraries(isc-firmware PRIVATE isc::firmware isc::drivers isc_tool_common isc_warnings)
if(ISC_WITH_SIM)
  target_link_libraries(isc-firmware PRIVATE isc_firmware_sim)
  set_source_files_properties(device_set.cpp PROPERTIES COMPILE_DEFINITIONS ISC_WITH_SIM=1)
endif()
install(TARGETS isc-firmware)
