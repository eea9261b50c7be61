target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/isc_kin_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/heap_counter_test.cpp)
