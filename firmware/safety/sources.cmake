target_sources(isc_firmware PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/safety_supervisor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stop_sequence.cpp)
