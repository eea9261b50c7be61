# isc_build_info: a small library with the project version and the git commit the
# binaries were built from (firmware/runtime/build_info.hpp). The commit is read at
# build time, not at configure time, so a tree configured once and rebuilt after new
# commits never reports a stale one; the generated source is rewritten only when it changes.
set(ISC_BUILD_INFO_CPP "${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp")
add_custom_target(isc_build_info_generate
  BYPRODUCTS "${ISC_BUILD_INFO_CPP}"
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${ISC_BUILD_INFO_CPP}
          -DVERSION=${PROJECT_VERSION} -P "${PROJECT_SOURCE_DIR}/cmake/IscBuildInfoScript.cmake"
  COMMENT "Reading the git commit for build_info.cpp"
  VERBATIM)
# cpu_level.cpp checks, before main, that the CPU has the level the rest was compiled for;
# it is compiled for the baseline level itself (the last -march wins).
add_library(isc_build_info STATIC "${ISC_BUILD_INFO_CPP}" "${PROJECT_SOURCE_DIR}/firmware/runtime/cpu_level.cpp")
set_source_files_properties("${PROJECT_SOURCE_DIR}/firmware/runtime/cpu_level.cpp" PROPERTIES
  COMPILE_OPTIONS "-march=x86-64;-mtune=generic" COMPILE_DEFINITIONS "ISC_CPU_LEVEL=\"${ISC_CPU}\"")
add_dependencies(isc_build_info isc_build_info_generate)
target_link_libraries(isc_build_info PRIVATE isc_warnings)
target_include_directories(isc_build_info PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/isc>)
set_target_properties(isc_build_info PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME build_info)
install(TARGETS isc_build_info EXPORT iscTargets)
