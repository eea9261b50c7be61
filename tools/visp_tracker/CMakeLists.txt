# The ViSP side of the vision link (docs/vision.md): isc_visp (the simulated camera, the
# tag tracker, the ViSP <-> record conversion), isc-visp-tracker (the process that
# publishes through the vision writer library) and isc-visp-sweep (the accuracy sweep).
# Built only when Debian's libvisp-dev (3.5) and libapriltag-dev are installed; ViSP never
# reaches isc::firmware or isc::drivers (they do not link this folder).
# The record's conversion rule (isc::Pose <-> isc_vision_pose, w >= 0) without ViSP: a
# simulator that publishes the scene truth links this, not ViSP.
add_library(isc_pose_record STATIC pose_record.cpp)
add_library(isc::pose_record ALIAS isc_pose_record)
target_include_directories(isc_pose_record PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(isc_pose_record PUBLIC isc::control isc::vision_writer PRIVATE isc_warnings)

if(NOT ISC_WITH_VISP)
  message(STATUS "isc: ISC_WITH_VISP is OFF: isc-visp-tracker not built")
  return()
endif()
find_package(VISP 3.5 QUIET COMPONENTS visp_core visp_detection visp_vision visp_robot visp_sensor visp_io)
find_package(apriltag QUIET CONFIG)
if(NOT VISP_FOUND OR NOT TARGET apriltag::apriltag)
  message(STATUS "isc: ViSP 3.5 or libapriltag not found: isc-visp-tracker not built "
                 "(tools/bootstrap installs libvisp-dev and libapriltag-dev)")
  return()
endif()
message(STATUS "isc: ViSP ${VISP_VERSION} and libapriltag found: building isc_visp and isc-visp-tracker")

# ViSP 3.5's headers are not C++20 (vpArray2D declares its constructors as
# `vpArray2D<Type>()`, rejected since GCC 11 in C++20 mode): the files that include them
# compile as C++17, and no ViSP header reaches any other file (the library's own headers
# that the simulators include, tracker_config.hpp, tag_scene_renderer.hpp and
# tag_tracker.hpp, hold plain types only).
function(isc_visp_cxx17)
  set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTIES COMPILE_OPTIONS -std=c++17)
endfunction()

set(isc_visp_sources_with_visp camera_intrinsics_file.cpp visp_pose_conversion.cpp tag_scene_renderer.cpp
                               body_pose_fit.cpp tag_tracker.cpp)
isc_visp_cxx17(${isc_visp_sources_with_visp})
add_library(isc_visp STATIC tracker_config.cpp tag_texture.cpp ${isc_visp_sources_with_visp})
add_library(isc::visp ALIAS isc_visp)
target_include_directories(isc_visp PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# ViSP's imported targets carry their include directories as SYSTEM: our warnings (and
# -Werror) stay on our code only.
target_link_libraries(isc_visp
  PUBLIC isc::control isc::hal isc::firmware isc::vision_writer isc::pose_record ${VISP_LIBRARIES}
  PRIVATE apriltag::apriltag apriltag::apriltag-utils isc_warnings)

# The process: sources, per-frame log and overlays, the command line. The simulators link
# isc_visp only (the lock-step hook renders and tracks in-process).
set(isc_visp_tracker_sources_with_visp v4l2_source.cpp image_folder_source.cpp detection_overlay.cpp)
isc_visp_cxx17(${isc_visp_tracker_sources_with_visp})
add_executable(isc-visp-tracker main.cpp frame_source.cpp scene_truth_source.cpp frame_log.cpp
                                ${isc_visp_tracker_sources_with_visp})
target_link_libraries(isc-visp-tracker PRIVATE isc_visp isc::drivers isc::vision_writer isc_tool_common isc_warnings)
install(TARGETS isc-visp-tracker)

# The accuracy sweep and replay behind docs/vision.md's tables.
add_executable(isc-visp-sweep sweep_main.cpp frame_log.cpp detection_overlay.cpp)
target_link_libraries(isc-visp-sweep PRIVATE isc_visp isc_tool_common isc_warnings)
install(TARGETS isc-visp-sweep)
