target_sources(isc_firmware PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/sim_cell.cpp)
