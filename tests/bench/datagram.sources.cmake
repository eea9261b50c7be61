target_sources(isc_bench PRIVATE ${CMAKE_CURRENT_LIST_DIR}/datagram_bench.cpp)
target_link_libraries(isc_bench PRIVATE isc::drivers)
