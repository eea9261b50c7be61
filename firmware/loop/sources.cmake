target_sources(isc_firmware PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/phase_timer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/firmware_loop.cpp)
