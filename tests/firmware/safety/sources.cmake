target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/safety_supervisor_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stop_sequence_test.cpp)
