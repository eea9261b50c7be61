target_sources(isc_control PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/corrector.cpp
  ${CMAKE_CURRENT_LIST_DIR}/force_cue.cpp)
