# control/trajectory: γ and η (eq. 1, 2), their control-point derivatives, operator reshaping
# (eq. 6, 7) and the per-tick merge of edits (eq. 3-5). control/math/so3.hpp is header-only.
target_sources(isc_control PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/bspline_basis.cpp
  ${CMAKE_CURRENT_LIST_DIR}/position_spline.cpp
  ${CMAKE_CURRENT_LIST_DIR}/quaternion_spline.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trajectory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sampling.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trajectory_parameters.cpp
  ${CMAKE_CURRENT_LIST_DIR}/initial_trajectory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/motion_directions.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trajectory_editor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/along_trajectory_motion.cpp)
