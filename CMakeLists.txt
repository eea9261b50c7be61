cmake_minimum_required(VERSION 3.25)
project(isc VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Integral shared control firmware for a two-arm teleoperation cell")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ISC_WERROR "Treat warnings as errors on our own targets" ON)
option(ISC_SANITIZE "Build everything with AddressSanitizer + UBSan (test configuration)" OFF)
option(ISC_EIGEN_NO_MALLOC "Make Eigen abort on any heap allocation inside guarded real-time regions of tests" ON)
option(ISC_BUILD_TESTS "Build the unit tests" ON)
option(ISC_BUILD_BENCHMARKS "Build the Google Benchmark target" ON)
option(ISC_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang only; see tools/run-fuzz)" OFF)
set(ISC_CPU "x86-64-v3" CACHE STRING
    "Target CPU level for -march (x86-64-v3 = AVX2+FMA, any x86 PC since ~2015); empty for the compiler default")
option(ISC_WITH_KDL "Compare against orocos-kdl in the benchmarks when it is installed" ON)
option(ISC_WITH_VISP "Build the ViSP tracker (tools/visp_tracker) when libvisp-dev and libapriltag-dev are installed" ON)

if(ISC_CPU)
  add_compile_options(-march=${ISC_CPU})
endif()
# -std=c++20 (no GNU extensions) turns FMA contraction off; the kinematics kernels
# are written for it. Results stay deterministic for a given binary.
add_compile_options(-ffp-contract=fast)
# No code reads errno after a math function; without this every sqrt carries a check and a
# libm call for negative arguments on the hot paths (IK, spline, collision).
add_compile_options(-fno-math-errno)

# Before any install() rule: CMAKE_INSTALL_DATADIR and friends must be set when they are used.
include(GNUInstallDirs)
include(cmake/IscWarnings.cmake)
include(cmake/IscSanitizers.cmake)
include(cmake/IscEmbed.cmake)

if(ISC_EIGEN_NO_MALLOC)
  # Active where eigen_assert is (non-NDEBUG builds, e.g. the sanitizer build);
  # the allocation counter in tests/support checks every build type.
  add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(PkgConfig REQUIRED)
# SHA-256 of the inputs (provenance); docs/dependencies.md.
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
# sd_notify: readiness and the service manager's watchdog (firmware/runtime/housekeeper.cpp).
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_package(Threads REQUIRED)
# The tools' command lines and JSON outputs (docs/dependencies.md); never in the loop.
find_package(CLI11 2.1 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)

include(cmake/IscBuildInfo.cmake)

add_subdirectory(control)
add_subdirectory(hal)
add_subdirectory(drivers)
add_subdirectory(firmware)
add_subdirectory(tools)

if(ISC_BUILD_TESTS OR ISC_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ISC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(cmake/IscInstall.cmake)
