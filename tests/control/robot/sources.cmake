target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/fast_trig_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viper_fk_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viper_ik_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/manipulability_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/wrist_jacobian_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/joint_limits_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reach_test.cpp)
