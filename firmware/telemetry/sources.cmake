target_sources(isc_firmware PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/telemetry_record.cpp
  ${CMAKE_CURRENT_LIST_DIR}/telemetry_ring.cpp)
