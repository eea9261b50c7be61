target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/master_coupling_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pspm_modulator_test.cpp)
