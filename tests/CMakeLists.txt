find_package(GTest REQUIRED)
include(GoogleTest)

# Counts heap allocations (operator new and, outside sanitizer builds, malloc) so
# tests can prove that real-time calls never allocate; shared fixtures live here too.
add_library(isc_test_support STATIC
  support/alloc_counter.cpp
  support/corrector_fixture.cpp
  support/test_data.cpp)
target_link_libraries(isc_test_support PUBLIC isc::control isc_heap_counter GTest::gtest PRIVATE isc_warnings)
target_include_directories(isc_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(isc_test_support PUBLIC ISC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# One test executable per top-level folder under test (docs/architecture.md, "Build"):
# its sources are listed here, by subfolder, so a file is never built by accident. Its tests
# carry the folder's name as a label (ctest -L control: what the portable tree runs).
function(isc_test_executable name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE isc_test_support GTest::gtest_main GTest::gmock isc_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endfunction()

if(ISC_BUILD_TESTS)
  isc_test_executable(isc_control_tests control
    control/camera/camera_servo_test.cpp
    control/corrector/corrector_test.cpp
    control/corrector/force_cue_test.cpp
    control/costs/collision_cost_test.cpp
    control/costs/cost_sum_test.cpp
    control/costs/joint_limit_cost_test.cpp
    control/costs/singularity_cost_test.cpp
    control/haptics/device_coupling_test.cpp
    control/haptics/master_coupling_test.cpp
    control/haptics/pspm_modulator_test.cpp
    control/math/fast_trig_test.cpp
    control/math/so3_test.cpp
    control/robot/joint_limits_test.cpp
    control/robot/manipulability_test.cpp
    control/robot/reach_test.cpp
    control/robot/viper_fk_test.cpp
    control/robot/viper_ik_test.cpp
    control/robot/wrist_jacobian_test.cpp
    control/trajectory/along_trajectory_motion_test.cpp
    control/trajectory/bspline_basis_test.cpp
    control/trajectory/initial_trajectory_test.cpp
    control/trajectory/motion_directions_test.cpp
    control/trajectory/position_spline_test.cpp
    control/trajectory/quaternion_spline_test.cpp
    control/trajectory/trajectory_editor_test.cpp
    control/trajectory/trajectory_test.cpp)

  isc_test_executable(isc_hal_tests hal
    hal/mocks_test.cpp)
  target_link_libraries(isc_hal_tests PRIVATE isc::hal)

  isc_test_executable(isc_drivers_tests drivers
    drivers/can/candump_socketcan_test.cpp
    drivers/can/cannelloni_wire_test.cpp
    drivers/can/cia402_bus_test.cpp
    drivers/can/cia402_test.cpp
    drivers/can/udp_can_transport_test.cpp
    drivers/clock/monotonic_clock_test.cpp
    drivers/common/datagram_test.cpp
    drivers/common/shared_memory_test.cpp
    drivers/joint_udp/joint_udp_test.cpp
    drivers/sim/cia402_sim_node_test.cpp
    drivers/sim/inprocess_can_transport_test.cpp
    drivers/sim/sim_cell_test.cpp
    drivers/sim/sim_cell_vision_test.cpp
    drivers/sim/sim_devices_test.cpp
    drivers/virtuose/virtuose_coupling_test.cpp
    drivers/virtuose/virtuose_link_test.cpp
    drivers/vision_shm/scene_truth_test.cpp
    drivers/vision_shm/vision_shm_test.cpp
    drivers/vision_shm/vision_sim_tool_test.cpp)
  target_link_libraries(isc_drivers_tests PRIVATE isc::drivers isc::sim isc::scene_truth)
  # The end-to-end vision tests run the isc-vision-sim tool and a plain C client of the
  # writer API (C99, C linker; the C++ warning target does not apply to C).
  add_dependencies(isc_drivers_tests isc-vision-sim)
  target_compile_definitions(isc_drivers_tests PRIVATE ISC_VISION_SIM_PATH="$<TARGET_FILE:isc-vision-sim>")
  add_executable(isc_vision_writer_c_client drivers/vision_shm/c_client.c)
  target_link_libraries(isc_vision_writer_c_client PRIVATE isc::vision_writer)
  target_compile_options(isc_vision_writer_c_client PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${ISC_WERROR}>:-Werror>)
  set_target_properties(isc_vision_writer_c_client PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF LINKER_LANGUAGE C)
  add_dependencies(isc_drivers_tests isc_vision_writer_c_client)
  target_compile_definitions(isc_drivers_tests PRIVATE
    ISC_VISION_C_CLIENT_PATH="$<TARGET_FILE:isc_vision_writer_c_client>")
  # The scene truth (docs/protocols.md): a plain C client of its writer too.
  add_executable(isc_scene_truth_c_client drivers/vision_shm/scene_truth_c_client.c)
  target_link_libraries(isc_scene_truth_c_client PRIVATE isc::scene_truth)
  target_compile_options(isc_scene_truth_c_client PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${ISC_WERROR}>:-Werror>)
  set_target_properties(isc_scene_truth_c_client PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF LINKER_LANGUAGE C)
  add_dependencies(isc_drivers_tests isc_scene_truth_c_client)
  target_compile_definitions(isc_drivers_tests PRIVATE
    ISC_SCENE_TRUTH_C_CLIENT_PATH="$<TARGET_FILE:isc_scene_truth_c_client>")

  # The VirtuoseAPI backend, compiled and run against a scripted stand-in of Haption's API
  # (drivers/virtuose/fake_api: the SDK is closed and not here; a deployment links the real one).
  isc_test_executable(isc_virtuose_api_tests drivers
    drivers/virtuose/virtuose_api_device_test.cpp
    drivers/virtuose/fake_api/fake_virtuose.cpp
    ${PROJECT_SOURCE_DIR}/drivers/virtuose/virtuose_api_device.cpp)
  target_include_directories(isc_virtuose_api_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/drivers/virtuose/fake_api)
  target_link_libraries(isc_virtuose_api_tests PRIVATE isc::drivers isc::sim isc::control)

  isc_test_executable(isc_firmware_tests firmware
    firmware/config/robot_config_test.cpp
    firmware/config/system_config_test.cpp
    firmware/config/declared_parameters_test.cpp
    firmware/controller/joint_command_test.cpp
    firmware/controller/joint_history_test.cpp
    firmware/controller/shared_controller_test.cpp
    firmware/loop/closed_loop_test.cpp
    firmware/loop/mocked_tick_test.cpp
    firmware/loop/no_syscall_test.cpp
    firmware/loop/stop_at_the_drives_test.cpp
    firmware/runtime/cpu_level_test.cpp
    firmware/runtime/realtime_test.cpp
    firmware/safety/safety_supervisor_test.cpp
    firmware/safety/stop_sequence_test.cpp
    firmware/telemetry/telemetry_test.cpp)
  target_link_libraries(isc_firmware_tests PRIVATE isc::firmware isc_firmware_sim isc::drivers)
  target_compile_definitions(isc_firmware_tests PRIVATE ISC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  isc_test_executable(isc_tools_tests tools
    tools/cell/bench_cell_events_test.cpp
    tools/cell/cell_setup_test.cpp
    tools/heap_counter_test.cpp
    tools/isc_kin_test.cpp
    tools/view/run_table_test.cpp
    tools/view/run_events_test.cpp
    tools/view/live_source_test.cpp)
  target_link_libraries(isc_tools_tests PRIVATE isc_kin_cli isc_view_core isc_cell_setup)
  target_compile_definitions(isc_tools_tests PRIVATE ISC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # The ViSP tracker (docs/vision.md), where tools/visp_tracker was built (ViSP and
  # libapriltag found). Files that include ViSP's headers compile as C++17 (its 3.5 headers
  # are not C++20; tools/visp_tracker/CMakeLists.txt).
  if(TARGET isc_visp)
    isc_test_executable(isc_visp_tests tools
      tools/visp_tracker/visp_pose_conversion_test.cpp
      tools/visp_tracker/render_track_test.cpp
      tools/visp_tracker/tracker_process_test.cpp)
    set_source_files_properties(tools/visp_tracker/visp_pose_conversion_test.cpp PROPERTIES COMPILE_OPTIONS -std=c++17)
    target_link_libraries(isc_visp_tests PRIVATE isc::visp isc::drivers isc::scene_truth)
    add_dependencies(isc_visp_tests isc-visp-tracker)
    target_compile_definitions(isc_visp_tests PRIVATE ISC_VISP_TRACKER_PATH="$<TARGET_FILE:isc-visp-tracker>"
                                                      ISC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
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
  # The pictures' choices: the scene figure's instants (first constraint and end always), both
  # arms' joints in joints.png. With the Python isc-sim plots with (matplotlib).
  add_test(NAME IscSim.PlotRun.SceneInstantsAndJoints
           COMMAND ${ISC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/plot_run_test.py)

  # The paper's experiments, whole, at full telemetry rate (docs/experiments.md, "Tests").
  # About 10 s each in Release; the sanitizer tree (-O1, ASan) would take minutes, so there
  # they are left out, like the benchmarks: the same code runs under ASan in the short
  # closed-loop and fault tests.
  set(sim_check bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/run_and_check.sh $<TARGET_FILE:isc-sim>)
  set(scenarios ${PROJECT_SOURCE_DIR}/config/scenarios)
  if(NOT ISC_SANITIZE)
    # push:FROM:TO:N:DOFS asks that a cue is felt while the operator pushes: |f| > 1 N in every
    # push, a thirtieth of the Virtuose 6D's peak force (Sect. IV: about 30 N), stated from the
    # device, not from the runs (the paper prints no magnitudes; its figures are plots). cue-dir
    # (issue #17 §2): in each push the largest |f_i| is along the commanded direction (Sect.
    # IV-A), and in experiment 2 along lambda_1 (Sect. IV-B: "particularly evident along
    # lambda_1, where the haptic feedback is the highest").
    # Every variant of an experiment (ideal, link, ViSP) is held to the same cues: experiment 1's
    # three phases (lambda_2, lambda_1, then lambda_3 whose cue is "mainly projected along m_1",
    # Sect. IV-A), experiment 2's push along lambda_1 and its second try.
    set(exp1_cues ${exp1_cues} push:68:88:1:3 cue-dir:7:34:2 cue-dir:51:57:1 cue-dir:68:88:1)
    set(exp2_cues ${exp2_cues} cue-dir:4:33:1 cue-dir:40:47:1)
    add_test(NAME IscSim.Experiment1
             COMMAND ${sim_check} ${scenarios}/experiment1.toml
                     final safety energy device-energy cues-off ${exp1_cues} no-jump view:5:0.1:1)
    add_test(NAME IscSim.Experiment2
             COMMAND ${sim_check} ${scenarios}/experiment2.toml
                     final safety energy device-energy cues-off ${exp2_cues} no-jump view:5:0.1:1)
    # Issue #17 §3: at the goal the wrist holds still (docs/experiments.md, "The wrist at the goal").
    add_test(NAME IscSim.WristAtTheGoal
             COMMAND ${sim_check} ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/wrist_at_goal.toml
                     final safety energy device-energy cues-off no-jump held:110:140:0.1)
    set_tests_properties(IscSim.Experiment1 IscSim.Experiment2 IscSim.WristAtTheGoal PROPERTIES LABELS experiment
                         TIMEOUT 300)
    # Issue #20: the experiments with the haptic link late, jittered and lossy during the
    # pushes (tests/tools/sim/link_*.toml, appended to the scenario); the work at the device
    # within the reservoir at every tick, and the cues still felt (docs/haptics.md).
    set(sim_link bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/run_with_faults.sh $<TARGET_FILE:isc-sim>)
    set(links ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim)
    add_test(NAME IscSim.Experiment1.Link.delay100_jitter5_loss50
             COMMAND ${sim_link} ${scenarios}/experiment1.toml ${links}/link_delay100_jitter5_loss50.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp1_cues})
    add_test(NAME IscSim.Experiment2.Link.delay100_jitter5_loss50
             COMMAND ${sim_link} ${scenarios}/experiment2.toml ${links}/link_delay100_jitter5_loss50.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp2_cues})
    add_test(NAME IscSim.Experiment1.Link.delay124
             COMMAND ${sim_link} ${scenarios}/experiment1.toml ${links}/link_delay124.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp1_cues})
    add_test(NAME IscSim.Experiment2.Link.delay124
             COMMAND ${sim_link} ${scenarios}/experiment2.toml ${links}/link_delay124.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp2_cues})
    add_test(NAME IscSim.Experiment2.Link.delay110_loss50
             COMMAND ${sim_link} ${scenarios}/experiment2.toml ${links}/link_delay110_loss50.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp2_cues})
    add_test(NAME IscSim.Experiment1.Link.delay110_loss50
             COMMAND ${sim_link} ${scenarios}/experiment1.toml ${links}/link_delay110_loss50.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp1_cues})
    # The largest jitter in range (50 ms) with the largest delay it leaves tolerated (74 ms).
    add_test(NAME IscSim.Experiment1.Link.delay74_jitter50
             COMMAND ${sim_link} ${scenarios}/experiment1.toml ${links}/link_delay74_jitter50.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp1_cues})
    add_test(NAME IscSim.Experiment2.Link.delay74_jitter50
             COMMAND ${sim_link} ${scenarios}/experiment2.toml ${links}/link_delay74_jitter50.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp2_cues})
    # Asymmetric: all of the tolerated round trip on one direction, the other direction 0.
    add_test(NAME IscSim.Experiment1.Link.up248_down0
             COMMAND ${sim_link} ${scenarios}/experiment1.toml ${links}/link_up248_down0.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp1_cues})
    add_test(NAME IscSim.Experiment2.Link.up248_down0
             COMMAND ${sim_link} ${scenarios}/experiment2.toml ${links}/link_up248_down0.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp2_cues})
    add_test(NAME IscSim.Experiment1.Link.up0_down248
             COMMAND ${sim_link} ${scenarios}/experiment1.toml ${links}/link_up0_down248.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp1_cues})
    add_test(NAME IscSim.Experiment2.Link.up0_down248
             COMMAND ${sim_link} ${scenarios}/experiment2.toml ${links}/link_up0_down248.toml
                     final safety device-energy link no-fault:haptic_delay cues-off ${exp2_cues})
    add_test(NAME IscSim.Experiment2.Link.delay140_beyond
             COMMAND ${sim_link} ${scenarios}/experiment2.toml ${links}/link_delay140_beyond.toml
                     safety device-energy link fault:haptic_delay:20:25)
    add_test(NAME IscSim.Experiment1.Link.delay140_beyond
             COMMAND ${sim_link} ${scenarios}/experiment1.toml ${links}/link_delay140_beyond.toml
                     safety device-energy link fault:haptic_delay:20:25)
    set_tests_properties(IscSim.Experiment1.Link.delay140_beyond IscSim.Experiment1.Link.delay100_jitter5_loss50 IscSim.Experiment2.Link.delay100_jitter5_loss50
                         IscSim.Experiment1.Link.delay124 IscSim.Experiment2.Link.delay124
                         IscSim.Experiment2.Link.delay110_loss50 IscSim.Experiment2.Link.delay140_beyond
                         IscSim.Experiment1.Link.delay110_loss50
                         IscSim.Experiment1.Link.delay74_jitter50 IscSim.Experiment2.Link.delay74_jitter50
                         IscSim.Experiment1.Link.up248_down0 IscSim.Experiment2.Link.up248_down0
                         IscSim.Experiment1.Link.up0_down248 IscSim.Experiment2.Link.up0_down248
                         PROPERTIES LABELS experiment TIMEOUT 400)
    # Issue #18: both experiments with the ViSP tracker measuring every capture, lock-step
    # (about 3.5 and 2.5 min of CPU: 3300 and 2400 frames rendered and tracked), every check
    # of the ideal runs.
    if(TARGET isc-visp-tracker)
      add_test(NAME IscSim.Experiment1.Visp
               COMMAND ${sim_link} ${scenarios}/experiment1.toml ${links}/vision_visp.toml
                       final safety energy device-energy cues-off ${exp1_cues} no-jump view:5:0.1:1)
      add_test(NAME IscSim.Experiment2.Visp
               COMMAND ${sim_link} ${scenarios}/experiment2.toml ${links}/vision_visp.toml
                       final safety energy device-energy cues-off ${exp2_cues} no-jump view:5:0.1:1)
      set_tests_properties(IscSim.Experiment1.Visp IscSim.Experiment2.Visp PROPERTIES LABELS experiment TIMEOUT 900)
      add_test(NAME IscSim.Visp.LockStepTrackingIsReproducible
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/isc_sim_visp_test.sh $<TARGET_FILE:isc-sim>
                       ${PROJECT_SOURCE_DIR})
      set_tests_properties(IscSim.Visp.LockStepTrackingIsReproducible PROPERTIES LABELS tools TIMEOUT 300)
    endif()
  endif()
  foreach(kind vision_dropout haptic_link_loss drive_fault)
    add_test(NAME IscSim.Fault.${kind}
             COMMAND ${sim_check} ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/fault_${kind}.toml
                     fault:${kind}:2.0:2.3 safety energy)
  endforeach()
  # The delay and the loss reach both ends: the energy is checked at the device.
  add_test(NAME IscSim.Fault.haptic_delay
           COMMAND ${sim_check} ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/fault_haptic_delay.toml
                   fault:haptic_delay:2.0:2.5 safety device-energy link)
  add_test(NAME IscSim.Fault.haptic_loss
           COMMAND ${sim_check} ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/fault_haptic_loss.toml
                   safety device-energy link no-fault:haptic_link_lost no-fault:haptic_delay)
  add_test(NAME IscSim.Fault.loop_stall
           COMMAND ${sim_check} ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/fault_loop_stall.toml
                   fault:loop_stall:1.5:2.2 safety energy)
  # The service units stay hardened: systemd's own rating, OK (< 5.0) or better.
  find_program(ISC_SYSTEMD_ANALYZE systemd-analyze)
  if(ISC_SYSTEMD_ANALYZE)
    foreach(unit isc-firmware isc-record)
      add_test(NAME Systemd.${unit}.RatedOkOrBetter
               COMMAND ${ISC_SYSTEMD_ANALYZE} security --offline=true --threshold=49
                       ${PROJECT_SOURCE_DIR}/config/systemd/${unit}.service)
    endforeach()
  endif()
  # ...and their system-call filters let through every call the programs make (strace of a
  # short run, checked against the unit's SystemCallFilter= lines as systemd expands them);
  # skipped (77) without strace or systemd-analyze.
  add_test(NAME Systemd.isc-firmware.SystemCallsAllowedByTheUnit
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/systemd/syscall_filter_test.py
                   ${PROJECT_SOURCE_DIR}/config/systemd/isc-firmware.service firmware
                   $<TARGET_FILE:isc-firmware> ${PROJECT_SOURCE_DIR}/config/sim.toml
                   ${PROJECT_SOURCE_DIR}/config/bench/cell.toml $<TARGET_FILE:isc-vision-sim>)
  add_test(NAME Systemd.isc-record.SystemCallsAllowedByTheUnit
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/systemd/syscall_filter_test.py
                   ${PROJECT_SOURCE_DIR}/config/systemd/isc-record.service record
                   $<TARGET_FILE:isc-firmware> ${PROJECT_SOURCE_DIR}/config/sim.toml $<TARGET_FILE:isc-record>)
  set_tests_properties(Systemd.isc-firmware.SystemCallsAllowedByTheUnit Systemd.isc-record.SystemCallsAllowedByTheUnit
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180
                       ENVIRONMENT "ISC_SANITIZED=$<IF:$<BOOL:${ISC_SANITIZE}>,1,0>")
  # RemoveIPC stays off in both: it would delete shared memory still in use (docs/deploy.md).
  foreach(unit isc-firmware isc-record)
    add_test(NAME Systemd.${unit}.KeepsRemoveIpcOff
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/systemd/remove_ipc_off_test.sh
                     ${PROJECT_SOURCE_DIR}/config/systemd/${unit}.service)
  endforeach()
endif()

# The CPU level (docs/timing.md, "CPU level"), on an emulated older CPU when QEMU's user
# mode is installed: a build for AVX2 refuses it with a message, and the portable build's
# control tests pass on it.
find_program(ISC_QEMU_X86_64 qemu-x86_64)
if(ISC_BUILD_TESTS AND ISC_QEMU_X86_64)
  # Not in the sanitizer tree: ASan's shadow memory is more than QEMU's user mode maps (the
  # emulated process is killed); the check itself is compiled alike in every tree.
  if(ISC_CPU MATCHES "^x86-64-v[34]$" AND NOT ISC_SANITIZE)
    add_test(NAME CpuLevel.AnOlderCpuIsRefusedWithAMessage
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/firmware/runtime/older_cpu_test.sh ${ISC_QEMU_X86_64}
                     $<TARGET_FILE:isc-kin> ${ISC_CPU})
  elseif(ISC_CPU STREQUAL "x86-64")
    add_test(NAME CpuLevel.ControlTestsOnACpuWithoutAvx
             COMMAND ${ISC_QEMU_X86_64} -cpu Nehalem $<TARGET_FILE:isc_control_tests> --gtest_brief=1)
    set_tests_properties(CpuLevel.ControlTestsOnACpuWithoutAvx PROPERTIES LABELS control TIMEOUT 300)
  endif()
endif()

if(ISC_BUILD_TESTS)
  add_test(NAME Build.EverySourceIsListed
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/build/every_source_listed_test.sh ${PROJECT_SOURCE_DIR})
  # Every executable's command line (--help, --version, exit 2) and the scripts' --help.
  # The ViSP tools only where ViSP was found (tools/visp_tracker/CMakeLists.txt).
  set(visp_tools)
  if(TARGET isc-visp-tracker)
    set(visp_tools $<TARGET_FILE:isc-visp-tracker> $<TARGET_FILE:isc-visp-sweep>)
  endif()
  add_test(NAME Tools.CommandLineContract
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/cli_contract_test.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:isc-firmware> $<TARGET_FILE:isc-sim> $<TARGET_FILE:isc-audit>
                   $<TARGET_FILE:isc-record> $<TARGET_FILE:isc-kin> $<TARGET_FILE:isc-vision-sim>
                   $<TARGET_FILE:isc-view> $<TARGET_FILE:isc-cell>
                   ${visp_tools})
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
    # The demo runs the embedded default unchanged, stall bound included (50 ms): alone, so
    # that the other tests cannot starve it past that bound (on a 2-core CI machine, a CPU
    # quota throttled for 100 ms does, and the firmware rightly stops).
    set_tests_properties(RunDemo.OnAFreshClone PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
  endif()
  # The bench (docs/bench.md): three processes in real time on 127.0.0.1; alone, so that a
  # parallel test cannot starve it (its time-supervision bounds are raised for this host too).
  add_test(NAME Bench.AShortScenarioThroughTheRealDrivers
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench/run_bench_test.py ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(Bench.AShortScenarioThroughTheRealDrivers PROPERTIES RUN_SERIAL TRUE TIMEOUT 180)
  # Each case is ~11 s of real time run alone: the sanitizer tree runs the stop paths only
  # (the device-end faults go through the same code, and CI's time is bounded).
  set(bench_faults sigterm kill cellstop)
  if(NOT ISC_SANITIZE)
    list(APPEND bench_faults estop drive_fault heartbeat_loss haptic_link_loss vision_dropout vision_future_timestamp
         datagram_loss loop_stall vision_killed haptic_delay)
  endif()
  foreach(case IN LISTS bench_faults)
    add_test(NAME Bench.Fault.${case}
             COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench/bench_faults_test.py ${PROJECT_SOURCE_DIR}
                     ${PROJECT_BINARY_DIR} ${case})
    set_tests_properties(Bench.Fault.${case} PROPERTIES RUN_SERIAL TRUE TIMEOUT 180)
  endforeach()
  # The bench with the ViSP tracker as its own process (issue #18): release only, alone.
  if(TARGET isc-visp-tracker AND NOT ISC_SANITIZE)
    add_test(NAME Bench.Visp.AShortScenarioOnTheTrackersPoses
             COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench/bench_visp_test.py ${PROJECT_SOURCE_DIR}
                     ${PROJECT_BINARY_DIR})
    set_tests_properties(Bench.Visp.AShortScenarioOnTheTrackersPoses PROPERTIES RUN_SERIAL TRUE TIMEOUT 180)
  endif()
  add_test(NAME IscRecord.DrainsTheFirmwaresTelemetryRing
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/record/isc_record_test.sh
                   $<TARGET_FILE:isc-firmware> $<TARGET_FILE:isc-record> ${PROJECT_SOURCE_DIR}/config/sim.toml)
endif()

if(ISC_BUILD_TESTS)
  # isc-view (docs/view.md): the page's JavaScript in Node's own runner, the API on a replay,
  # and the page in Debian's headless Chromium on a replay and live against isc-firmware
  # (skipped, 77, only where chromium is absent; tools/bootstrap installs it). Screenshots
  # go to test-artifacts/view/ in the build tree.
  set(view_tests ${CMAKE_CURRENT_SOURCE_DIR}/tools/view)
  set(view_artifacts ${PROJECT_BINARY_DIR}/test-artifacts/view)
  find_program(ISC_NODE node REQUIRED)
  add_test(NAME IscView.Page.JavaScript COMMAND ${ISC_NODE} --test ${view_tests}/page/)
  add_test(NAME IscView.ApiOnAReplay
           COMMAND bash ${view_tests}/isc_view_api_test.sh $<TARGET_FILE:isc-sim> $<TARGET_FILE:isc-view>
                   $<TARGET_FILE:isc-kin> ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/short.toml)
  if(NOT ISC_SANITIZE)
    # The browser is the slow part (~10 s a page load on a loaded 2-core machine): release only;
    # the same server code runs under ASan in IscView.ApiOnAReplay and the LiveSource test.
    add_test(NAME IscView.Browser.Replay
             COMMAND bash ${view_tests}/browser_replay_test.sh $<TARGET_FILE:isc-sim> $<TARGET_FILE:isc-view>
                     $<TARGET_FILE:isc-kin> ${CMAKE_CURRENT_SOURCE_DIR}/tools/sim/short.toml ${view_artifacts}
                     ${ISC_PYTHON})
    add_test(NAME IscView.Browser.Live
             COMMAND bash ${view_tests}/browser_live_test.sh $<TARGET_FILE:isc-firmware> $<TARGET_FILE:isc-view>
                     ${PROJECT_SOURCE_DIR}/config/sim.toml ${view_artifacts} ${ISC_PYTHON})
    # Beside IscView.Browser.Live: one /api/live client that never reads and one that does, on
    # isc-firmware --duration: the normal one still gets >= 30 frames/s, the follower loses no
    # record, the firmware exits 0 (behaviour, not timing: docs/view.md).
    add_test(NAME IscView.Live.AStalledClientDropsFramesNeverTheRing
             COMMAND ${ISC_PYTHON} ${view_tests}/live_slow_client_test.py $<TARGET_FILE:isc-firmware>
                     $<TARGET_FILE:isc-view> ${PROJECT_SOURCE_DIR}/config/sim.toml)
    set_tests_properties(IscView.Browser.Replay IscView.Browser.Live IscView.Live.AStalledClientDropsFramesNeverTheRing
                         PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS browser)
  endif()
endif()
