# isc-vision-sim: stands in for the ViSP tracker, publishing simulated cMo and cMg at
# 30 Hz through the vision writer library (the same C API a ViSP program links), or
# relaying a simulated cell's camera view (--scene: the bench's vision process).
add_executable(isc-vision-sim main.cpp scene_relay.cpp)
target_link_libraries(isc-vision-sim PRIVATE isc::vision_writer isc::drivers isc_tool_common isc_warnings)
install(TARGETS isc-vision-sim)
