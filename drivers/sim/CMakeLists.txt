# isc::sim — the simulated cell behind the HAL, like any other driver (ArduPilot's
# AP_HAL_SITL beside AP_HAL_Linux): the cell's dynamics (SimCell: the haptic device with
# the operator's hand, both arms' drives, the camera and its tracker), the simulated HAL
# devices, the device ends of each wire protocol (Virtuose gateway, CiA 402 nodes on an
# in-process bus, the joint UDP bridge) and the scripted hand. Linked by isc-sim,
# isc-audit, the tests, the bench's isc-cell and, with ISC_WITH_SIM (default ON),
# isc-firmware for hal = "sim".
add_library(isc_sim STATIC
  sim_cell.cpp
  scripted_hand.cpp
  virtuose_device_simulator.cpp
  datagram_delay_line.cpp
  cia402_sim_node.cpp
  inprocess_can_transport.cpp
  joint_udp_drive_simulator.cpp)
add_library(isc::sim ALIAS isc_sim)
target_include_directories(isc_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/isc>)
target_link_libraries(isc_sim PUBLIC isc::drivers isc::control isc::hal PRIVATE isc_warnings)
set_target_properties(isc_sim PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sim)
install(TARGETS isc_sim EXPORT iscTargets)

# The bench's cell (isc-cell, docs/bench.md): the simulated cell behind the device ends of
# every wire, in real time, with its event log. A tool's library, not installed.
add_library(isc_bench_cell STATIC bench_cell.cpp)
target_link_libraries(isc_bench_cell PUBLIC isc::sim isc::vision_writer isc::scene_truth PRIVATE nlohmann_json::nlohmann_json isc_warnings)
