# isc-view: the cell in the browser, live or on a replay (docs/view.md). Never in the loop.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_program(ISC_NPM npm)

add_library(isc_view_core STATIC run_table.cpp view_geometry.cpp frame_pose.cpp run_source.cpp replay_source.cpp
                                 live_source.cpp view_server.cpp)
target_link_libraries(isc_view_core PUBLIC isc_cell_pictures isc::drivers isc::sim PkgConfig::HTTPLIB Threads::Threads
                                     PRIVATE isc_warnings)
target_include_directories(isc_view_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)

# three.js from npm, pinned by package-lock.json, fetched at build time into the build tree
# (npm's cache makes a rebuild offline) and served by isc-view: the page never needs a CDN.
set(npm_dir "${CMAKE_CURRENT_BINARY_DIR}/npm")
set(vendor_dir "${CMAKE_CURRENT_BINARY_DIR}/vendor")
set(web_dir "${CMAKE_CURRENT_SOURCE_DIR}/web")
if(NOT ISC_NPM)
  message(FATAL_ERROR "npm not found: isc-view vendors three.js from npm (tools/bootstrap installs nodejs and npm)")
endif()
add_custom_command(
  OUTPUT "${vendor_dir}/three.module.min.js" "${vendor_dir}/addons/controls/OrbitControls.js"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${npm_dir}" "${vendor_dir}/addons/controls"
  COMMAND ${CMAKE_COMMAND} -E copy "${web_dir}/package.json" "${web_dir}/package-lock.json" "${npm_dir}"
  COMMAND ${ISC_NPM} ci --prefix "${npm_dir}" --ignore-scripts --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E copy "${npm_dir}/node_modules/three/build/three.module.min.js" "${vendor_dir}/"
  COMMAND ${CMAKE_COMMAND} -E copy "${npm_dir}/node_modules/three/examples/jsm/controls/OrbitControls.js"
          "${vendor_dir}/addons/controls/"
  COMMAND ${CMAKE_COMMAND} -E copy "${npm_dir}/node_modules/three/LICENSE" "${vendor_dir}/THREE-LICENSE"
  DEPENDS "${web_dir}/package.json" "${web_dir}/package-lock.json"
  COMMENT "three.js from npm (package-lock.json) into ${vendor_dir}")
add_custom_target(isc_view_vendor DEPENDS "${vendor_dir}/three.module.min.js")

add_executable(isc-view main.cpp)
target_link_libraries(isc-view PRIVATE isc_view_core isc_tool_common isc_warnings)
target_compile_definitions(isc-view PRIVATE ISC_VIEW_WEB_DIR="${web_dir}" ISC_VIEW_VENDOR_DIR="${vendor_dir}")
add_dependencies(isc-view isc_view_vendor)
install(TARGETS isc-view)
install(DIRECTORY web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/isc/view
        PATTERN "package*.json" EXCLUDE PATTERN "node_modules" EXCLUDE)
install(DIRECTORY "${vendor_dir}/" DESTINATION ${CMAKE_INSTALL_DATADIR}/isc/view/vendor)
