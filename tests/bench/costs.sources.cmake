target_sources(isc_bench PRIVATE ${CMAKE_CURRENT_LIST_DIR}/costs_bench.cpp)
