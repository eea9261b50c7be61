target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/run_table_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/run_events_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/live_source_test.cpp)
target_link_libraries(${name} PRIVATE isc_view_core)
