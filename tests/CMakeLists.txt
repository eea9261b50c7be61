find_package(GTest REQUIRED)
include(GoogleTest)

# Counts heap allocations (operator new and, outside sanitizer builds, malloc) so
# tests can prove that real-time calls never allocate.
add_library(isc_test_support STATIC support/alloc_counter.cpp support/test_data.cpp)
target_link_libraries(isc_test_support PUBLIC isc::control isc_heap_counter GTest::gtest PRIVATE isc_warnings)
target_include_directories(isc_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(isc_test_support PUBLIC ISC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# One test executable per top-level folder under test; each subfolder lists its
# own files in sources.cmake (target_sources on the executable named there).
function(isc_test_executable name folder)
  file(GLOB lists CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*/sources.cmake"
                                    "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/sources.cmake")
  add_executable(${name})
  foreach(list IN LISTS lists)
    include("${list}")
  endforeach()
  target_link_libraries(${name} PRIVATE isc_test_support GTest::gtest_main GTest::gmock isc_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

if(ISC_BUILD_TESTS)
  isc_test_executable(isc_control_tests control)
  isc_test_executable(isc_firmware_tests firmware)
  target_link_libraries(isc_firmware_tests PRIVATE isc::firmware isc::drivers)
  target_compile_definitions(isc_firmware_tests PRIVATE ISC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  isc_test_executable(isc_tools_tests tools)
  target_link_libraries(isc_tools_tests PRIVATE isc_kin_cli)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/drivers/sources.cmake")
    isc_test_executable(isc_drivers_tests drivers)
    target_link_libraries(isc_drivers_tests PRIVATE isc::drivers)
  endif()
endif()

if(ISC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(ISC_BUILD_TESTS)
  add_test(NAME IscSim.ContractDeterminismAndBadScenario
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/isc_sim_test.sh $<TARGET_FILE:isc-sim>)
  add_test(NAME IscSim.InstalledUsesItsInstalledPlotScript
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/installed_plot_script_test.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/short.toml)

  # The paper's experiments, whole, at full telemetry rate (docs/experiments.md, "Tests").
  # About 10 s each in Release; the sanitizer tree (-O1, ASan) would take minutes, so there
  # they are left out, like the benchmarks: the same code runs under ASan in the short
  # closed-loop and fault tests.
  set(sim_check bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/run_and_check.sh $<TARGET_FILE:isc-sim>)
  set(scenarios ${PROJECT_SOURCE_DIR}/config/scenarios)
  if(NOT ISC_SANITIZE)
    add_test(NAME IscSim.Experiment1
             COMMAND ${sim_check} ${scenarios}/experiment1.toml
                     final safety energy cues-off push:7:34:2:2 push:51:57:3:1 no-jump)
    add_test(NAME IscSim.Experiment2
             COMMAND ${sim_check} ${scenarios}/experiment2.toml
                     final safety energy cues-off push:4:33:3:13 push:40:47:2:1 no-jump)
    set_tests_properties(IscSim.Experiment1 IscSim.Experiment2 PROPERTIES LABELS experiment TIMEOUT 300)
  endif()
  foreach(kind vision_dropout haptic_link_loss haptic_delay drive_fault)
    add_test(NAME IscSim.Fault.${kind}
             COMMAND ${sim_check} ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/fault_${kind}.toml
                     fault:${kind}:2.0:2.3 safety energy)
  endforeach()
  add_test(NAME IscSim.Fault.loop_stall
           COMMAND ${sim_check} ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/fault_loop_stall.toml
                   fault:loop_stall:1.5:1.8 safety energy)
  # The service units stay hardened: systemd's own rating, OK (< 5.0) or better.
  find_program(ISC_SYSTEMD_ANALYZE systemd-analyze)
  if(ISC_SYSTEMD_ANALYZE)
    foreach(unit isc-firmware isc-record)
      add_test(NAME Systemd.${unit}.RatedOkOrBetter
               COMMAND ${ISC_SYSTEMD_ANALYZE} security --offline=true --threshold=49
                       ${PROJECT_SOURCE_DIR}/config/systemd/${unit}.service)
    endforeach()
  endif()
endif()

if(ISC_BUILD_TESTS)
  # Every executable's command line (--help, --version, exit 2) and the scripts' --help.
  # The ViSP tools only where ViSP was found (tools/visp_tracker/CMakeLists.txt).
  set(visp_tools)
  if(TARGET isc-visp-tracker)
    set(visp_tools $<TARGET_FILE:isc-visp-tracker> $<TARGET_FILE:isc-visp-sweep>)
  endif()
  add_test(NAME Tools.CommandLineContract
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/cli_contract_test.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:isc-firmware> $<TARGET_FILE:isc-sim> $<TARGET_FILE:isc-audit>
                   $<TARGET_FILE:isc-record> $<TARGET_FILE:isc-kin> $<TARGET_FILE:isc-vision-sim> ${visp_tools})
  add_test(NAME IscFirmware.ExitCodes
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/firmware/main/isc_firmware_exit_test.sh
                   $<TARGET_FILE:isc-firmware> ${PROJECT_SOURCE_DIR}/config/sim.toml)
  add_test(NAME IscFirmware.SignalsStallsWatchdogAndSharedMemory
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/firmware/main/isc_firmware_process_test.py
                   $<TARGET_FILE:isc-firmware> ${PROJECT_SOURCE_DIR}/config/sim.toml)
  add_test(NAME IscAudit.ExitCodeFollowsTheGate
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/audit/isc_audit_gate_test.sh $<TARGET_FILE:isc-audit>)
  if(NOT ISC_SANITIZE)
    # README's main command on a fresh clone (experiment 2 in full: Release only, like the experiments).
    add_test(NAME RunDemo.OnAFreshClone
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/demo/run_demo_clone_test.sh ${PROJECT_SOURCE_DIR}
                     ${PROJECT_BINARY_DIR})
    set_tests_properties(RunDemo.OnAFreshClone PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endif()
  add_test(NAME IscRecord.DrainsTheFirmwaresTelemetryRing
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/record/isc_record_test.sh
                   $<TARGET_FILE:isc-firmware> $<TARGET_FILE:isc-record> ${PROJECT_SOURCE_DIR}/config/sim.toml)
endif()
