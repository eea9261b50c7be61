target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/corrector_fixture.cpp
  ${CMAKE_CURRENT_LIST_DIR}/corrector_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/force_cue_test.cpp)
