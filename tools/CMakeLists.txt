# Command-line tools integrators use offline and on the cell.

# What every executable shares: the command line (CLI11: --help, --version, exit code 2),
# checked output files, starting a helper without a shell.
add_library(isc_tool_common STATIC common/command_line.cpp common/output_file.cpp common/spawn.cpp)
target_include_directories(isc_tool_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(isc_tool_common PUBLIC CLI11::CLI11 isc_build_info PRIVATE isc_warnings)

add_library(isc_kin_cli STATIC kin/kin_cli.cpp)
target_link_libraries(isc_kin_cli PUBLIC isc::firmware isc_tool_common PRIVATE isc_warnings)
target_include_directories(isc_kin_cli PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)

add_executable(isc-kin kin/main.cpp)
target_link_libraries(isc-kin PRIVATE isc_kin_cli isc_warnings)
install(TARGETS isc-kin)

add_executable(isc-record record/main.cpp)
target_link_libraries(isc-record PRIVATE isc::firmware isc::drivers isc_tool_common isc_warnings)
install(TARGETS isc-record)

# The cell's pictures (isc-sim's scene files, isc-view): poses from the real Viper model,
# the geometry as JSON, the run's events.
add_library(isc_cell_pictures STATIC common/cell_pose.cpp common/scene_json.cpp common/run_events.cpp)
target_link_libraries(isc_cell_pictures PUBLIC isc::firmware nlohmann_json::nlohmann_json PRIVATE isc_warnings)
target_include_directories(isc_cell_pictures PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)

add_library(isc_scenario STATIC sim/scenario.cpp)
target_link_libraries(isc_scenario PUBLIC isc::firmware isc::sim PRIVATE isc_warnings)
target_include_directories(isc_scenario PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)

add_executable(isc-sim sim/main.cpp sim/plan_costs.cpp sim/scene_rows.cpp)
target_link_libraries(isc-sim PRIVATE isc_scenario isc_firmware_sim isc_tool_common isc_cell_pictures
                                      nlohmann_json::nlohmann_json isc_warnings)
# GCC 12 reports a false -Wrestrict on std::string concatenation (GCC bug 105329).
target_compile_options(isc-sim PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
# Debian's interpreter, where python3-matplotlib lives (a pyenv or venv python3 earlier in
# PATH would not have it).
if(EXISTS /usr/bin/python3)
  set(ISC_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib for isc-sim's plots")
else()
  set(ISC_PYTHON python3 CACHE FILEPATH "Python with matplotlib for isc-sim's plots")
endif()
target_compile_definitions(isc-sim PRIVATE ISC_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/sim/plot_run.py"
                                           ISC_PYTHON="${ISC_PYTHON}")
install(TARGETS isc-sim)
install(FILES sim/plot_run.py sim/plot_scene.py DESTINATION ${CMAKE_INSTALL_DATADIR}/isc)

# Heap accounting by malloc interposition: linked by isc-audit and the test executables.
add_library(isc_heap_counter STATIC common/heap_counter.cpp)
target_include_directories(isc_heap_counter PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(isc_heap_counter PRIVATE isc_warnings)

add_executable(isc-audit audit/main.cpp)
target_link_libraries(isc-audit PRIVATE isc::firmware isc_firmware_sim isc_heap_counter isc_tool_common nlohmann_json::nlohmann_json
                                        isc_warnings)
target_include_directories(isc-audit PRIVATE ${PROJECT_SOURCE_DIR})
install(TARGETS isc-audit)

add_subdirectory(vision_sim)
add_subdirectory(visp_tracker)  # isc-visp-tracker, isc-visp-sweep: built when ViSP is found
# isc-sim's [vision] source = "visp" (lock-step ViSP tracking of rendered views), with ViSP only.
if(TARGET isc_visp)
  target_sources(isc-sim PRIVATE sim/visp_vision.cpp)
  target_link_libraries(isc-sim PRIVATE isc::visp)
  target_compile_definitions(isc-sim PRIVATE ISC_HAVE_VISP)
endif()
add_subdirectory(view)

# isc-cell (docs/bench.md): the simulated cell on the wire, in its own process.
add_library(isc_cell_setup STATIC cell/cell_setup.cpp)
target_link_libraries(isc_cell_setup PUBLIC isc_scenario isc_firmware_sim isc_bench_cell PRIVATE isc_warnings)
target_include_directories(isc_cell_setup PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
add_executable(isc-cell cell/main.cpp)
target_link_libraries(isc-cell PRIVATE isc_cell_setup isc_tool_common nlohmann_json::nlohmann_json isc_warnings)
target_compile_options(isc-cell PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)  # GCC bug 105329, as isc-sim
install(TARGETS isc-cell)
