target_sources(isc_bench PRIVATE ${CMAKE_CURRENT_LIST_DIR}/tick_bench.cpp)
target_link_libraries(isc_bench PRIVATE isc::firmware isc_firmware_sim)
