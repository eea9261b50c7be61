target_sources(isc_control PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/viper_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viper_kinematics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viper_ik.cpp
  ${CMAKE_CURRENT_LIST_DIR}/manipulability.cpp
  ${CMAKE_CURRENT_LIST_DIR}/wrist_jacobian.cpp
  ${CMAKE_CURRENT_LIST_DIR}/joint_limits.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reach.cpp)
