# The ViSP tracker's tests (docs/vision.md), when tools/visp_tracker was built.
if(TARGET isc_visp)
  # Files that include ViSP's headers compile as C++17 (tools/visp_tracker/CMakeLists.txt).
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/visp_pose_conversion_test.cpp PROPERTIES COMPILE_OPTIONS -std=c++17)
  target_sources(${name} PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/visp_pose_conversion_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/render_track_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/tracker_process_test.cpp)
  target_link_libraries(${name} PRIVATE isc::visp isc::drivers isc::scene_truth)
  add_dependencies(${name} isc-visp-tracker)
  target_compile_definitions(${name} PRIVATE ISC_VISP_TRACKER_PATH="$<TARGET_FILE:isc-visp-tracker>"
                                             ISC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
