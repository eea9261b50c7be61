target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/vision_shm_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision_sim_tool_test.cpp)
# The end-to-end tests run the isc-vision-sim tool and a plain C client of the writer
# API (C99, C linker, the C++ warning target does not apply to C).
if(TARGET isc-vision-sim)
  add_dependencies(${name} isc-vision-sim)
  target_compile_definitions(${name} PRIVATE ISC_VISION_SIM_PATH="$<TARGET_FILE:isc-vision-sim>")
endif()
add_executable(isc_vision_writer_c_client ${CMAKE_CURRENT_LIST_DIR}/c_client.c)
target_link_libraries(isc_vision_writer_c_client PRIVATE isc::vision_writer)
target_compile_options(isc_vision_writer_c_client PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${ISC_WERROR}>:-Werror>)
set_target_properties(isc_vision_writer_c_client PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF LINKER_LANGUAGE C)
add_dependencies(${name} isc_vision_writer_c_client)
target_compile_definitions(${name} PRIVATE ISC_VISION_C_CLIENT_PATH="$<TARGET_FILE:isc_vision_writer_c_client>")
# The scene truth: the reader and writer in-process, and a plain C client of the writer.
target_sources(${name} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/scene_truth_test.cpp)
add_executable(isc_scene_truth_c_client ${CMAKE_CURRENT_LIST_DIR}/scene_truth_c_client.c)
target_link_libraries(isc_scene_truth_c_client PRIVATE isc::scene_truth)
target_compile_options(isc_scene_truth_c_client PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${ISC_WERROR}>:-Werror>)
set_target_properties(isc_scene_truth_c_client PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF LINKER_LANGUAGE C)
add_dependencies(${name} isc_scene_truth_c_client)
target_compile_definitions(${name} PRIVATE ISC_SCENE_TRUTH_C_CLIENT_PATH="$<TARGET_FILE:isc_scene_truth_c_client>")
