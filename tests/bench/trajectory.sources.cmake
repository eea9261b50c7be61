target_sources(isc_bench PRIVATE ${CMAKE_CURRENT_LIST_DIR}/trajectory_bench.cpp)
