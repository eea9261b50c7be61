target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/so3_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bspline_basis_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/position_spline_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/quaternion_spline_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trajectory_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/initial_trajectory_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/motion_directions_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trajectory_editor_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/along_trajectory_motion_test.cpp)
