# isc-vision-sim: stands in for the ViSP tracker, publishing simulated cMo and cMg at
# 30 Hz through the vision writer library (the same C API a ViSP program links).
add_executable(isc-vision-sim main.cpp)
target_link_libraries(isc-vision-sim PRIVATE isc::vision_writer isc_tool_common isc_warnings)
install(TARGETS isc-vision-sim)
