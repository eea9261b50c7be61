target_sources(isc_control PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/master_coupling.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pspm_modulator.cpp)
