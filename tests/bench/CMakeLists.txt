find_package(benchmark REQUIRED)
add_executable(isc_bench
  corrector_bench.cpp
  costs_bench.cpp
  datagram_bench.cpp
  kinematics_bench.cpp
  tick_bench.cpp
  trajectory_bench.cpp)
target_link_libraries(isc_bench PRIVATE isc::control isc::firmware isc_firmware_sim isc::drivers isc_test_support
                                        benchmark::benchmark_main isc_warnings)

if(ISC_WITH_KDL)
  find_package(orocos_kdl QUIET)
  if(orocos_kdl_FOUND)
    message(STATUS "isc_bench: comparing against orocos-kdl ${orocos_kdl_VERSION}")
    target_sources(isc_bench PRIVATE kdl_viper_bench.cpp)
    target_include_directories(isc_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(isc_bench PRIVATE ${orocos_kdl_LIBRARIES})
  endif()
endif()

# BM_TagDetect640x480, BM_TagRender640x480 (docs/vision.md): where tools/visp_tracker was
# built (ViSP and libapriltag found).
if(TARGET isc_visp)
  target_sources(isc_bench PRIVATE visp_bench.cpp)
  target_link_libraries(isc_bench PRIVATE isc::visp)
endif()
