target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/telemetry_test.cpp)
