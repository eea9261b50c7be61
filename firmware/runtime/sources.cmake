target_sources(isc_firmware PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/realtime.cpp
  ${CMAKE_CURRENT_LIST_DIR}/periodic_runner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/provenance.cpp
  ${CMAKE_CURRENT_LIST_DIR}/housekeeper.cpp)
