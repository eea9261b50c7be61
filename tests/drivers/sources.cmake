target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/hal_sim_test.cpp)
