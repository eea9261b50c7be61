target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/joint_limit_cost_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/singularity_cost_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/collision_cost_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cost_sum_test.cpp)
