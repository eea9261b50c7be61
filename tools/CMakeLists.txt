# Command-line tools integrators use offline and on the cell.
add_library(isc_kin_cli STATIC kin/kin_cli.cpp)
target_link_libraries(isc_kin_cli PUBLIC isc::firmware PRIVATE isc_warnings)
target_include_directories(isc_kin_cli PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)

add_executable(isc-kin kin/main.cpp)
target_link_libraries(isc-kin PRIVATE isc_kin_cli isc_warnings)
install(TARGETS isc-kin)

add_executable(isc-record record/main.cpp)
target_link_libraries(isc-record PRIVATE isc::firmware isc_warnings)
install(TARGETS isc-record)

# Tools owned by other areas add their own folder with a CMakeLists.txt.
foreach(tool vision_sim)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt")
    add_subdirectory(${tool})
  endif()
endforeach()
