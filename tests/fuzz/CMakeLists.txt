# libFuzzer harnesses for every parser of outside input (tests/fuzz/README, tools/run-fuzz).
# Built only in a dedicated clang tree configured with -DISC_FUZZ=ON; tools/run-fuzz
# passes -fsanitize=address,undefined,fuzzer-no-link in CMAKE_C(XX)_FLAGS so the
# project's libraries are instrumented, and each harness links -fsanitize=fuzzer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "isc: ISC_FUZZ=ON needs clang (libFuzzer); configure a separate tree with "
                      "-DCMAKE_CXX_COMPILER=clang++ (see tools/run-fuzz)")
endif()

set(ISC_FUZZ_CORPUS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/corpus")

# isc_fuzz_target(<name> LIBS <lib>...): fuzz_<name> from fuzz_<name>.cpp.
function(isc_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS} isc_warnings)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE ISC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_property(GLOBAL APPEND PROPERTY ISC_FUZZ_TARGETS fuzz_${name})
endfunction()

isc_fuzz_target(virtuose_datagram LIBS isc::drivers)
isc_fuzz_target(joint_udp_datagram LIBS isc::drivers)
isc_fuzz_target(cia402_bus LIBS isc::drivers)
isc_fuzz_target(cannelloni_datagram LIBS isc::drivers)
isc_fuzz_target(vision_shm_record LIBS isc::drivers)
isc_fuzz_target(datagram_link LIBS isc::drivers isc::sim)
isc_fuzz_target(vision_shm_reader LIBS isc::drivers)
isc_fuzz_target(telemetry_reader LIBS isc::firmware)
isc_fuzz_target(system_config LIBS isc::firmware)
isc_fuzz_target(robot_config LIBS isc::firmware)
isc_fuzz_target(scenario LIBS isc_scenario)

# Seed generator for the binary formats (plain program, no libFuzzer main).
add_executable(isc_fuzz_make_seeds make_seeds.cpp)
target_link_libraries(isc_fuzz_make_seeds PRIVATE isc::drivers isc::firmware isc_warnings)
target_include_directories(isc_fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR})

get_property(isc_fuzz_targets GLOBAL PROPERTY ISC_FUZZ_TARGETS)
add_custom_target(isc_fuzz DEPENDS ${isc_fuzz_targets})
