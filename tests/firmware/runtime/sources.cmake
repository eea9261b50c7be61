target_sources(${name} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/realtime_test.cpp)
