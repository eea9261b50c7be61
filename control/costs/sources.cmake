target_sources(isc_control PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/joint_limit_cost.cpp
  ${CMAKE_CURRENT_LIST_DIR}/singularity_cost.cpp
  ${CMAKE_CURRENT_LIST_DIR}/collision_shape.cpp
  ${CMAKE_CURRENT_LIST_DIR}/convex_distance.cpp
  ${CMAKE_CURRENT_LIST_DIR}/collision_cost.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cost_sum.cpp)
