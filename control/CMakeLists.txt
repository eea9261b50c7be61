# isc::control — the mathematics of the paper: kinematics, trajectories, costs,
# corrector, cues and passivity. Links Eigen (and libccd for collision) only:
# it knows nothing of devices, sockets or threads.
find_package(ccd REQUIRED)

# One explicit source list per target, in the target's CMakeLists.txt (the project's one
# convention). control/math is header-only: fixed-size types and inline kernels.
add_library(isc_control
  camera/image_features.cpp
  parameters/parameter.cpp
  camera/camera_servo.cpp
  corrector/corrector.cpp
  corrector/force_cue.cpp
  costs/joint_limit_cost.cpp
  costs/singularity_cost.cpp
  costs/collision_shape.cpp
  costs/convex_distance.cpp
  costs/collision_cost.cpp
  costs/cost_sum.cpp
  haptics/device_coupling.cpp
  haptics/master_coupling.cpp
  haptics/pspm_modulator.cpp
  robot/viper_model.cpp
  robot/viper_kinematics.cpp
  robot/viper_ik.cpp
  robot/manipulability.cpp
  robot/wrist_jacobian.cpp
  robot/joint_limits.cpp
  robot/reach.cpp
  trajectory/bspline_basis.cpp
  trajectory/position_spline.cpp
  trajectory/quaternion_spline.cpp
  trajectory/trajectory.cpp
  trajectory/sampling.cpp
  trajectory/trajectory_parameters.cpp
  trajectory/initial_trajectory.cpp
  trajectory/motion_directions.cpp
  trajectory/trajectory_editor.cpp
  trajectory/along_trajectory_motion.cpp)
add_library(isc::control ALIAS isc_control)

target_include_directories(isc_control PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/isc>)
target_link_libraries(isc_control PUBLIC Eigen3::Eigen PRIVATE ccd isc_warnings)
target_compile_features(isc_control PUBLIC cxx_std_20)
set_target_properties(isc_control PROPERTIES OUTPUT_NAME isc_control EXPORT_NAME control POSITION_INDEPENDENT_CODE ON)
if(ISC_CPU)
  # Eigen's fixed-size types are aligned for the vector width -march enables: code that
  # uses the library must be compiled for the same level, so the option travels with it.
  target_compile_options(isc_control INTERFACE -march=${ISC_CPU})
endif()
install(TARGETS isc_control EXPORT iscTargets)
