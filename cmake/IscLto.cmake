# Link-time optimisation of the real-time executables. The sources are split into small
# files with one job each; without LTO every call between them (the corrector into the
# IK, the collision cost into GJK) is an opaque call, and the corrector pass runs ~1.6×
# slower. The libraries are compiled to "fat" objects (GIMPLE + machine code): the
# executables that run the loop link them with -flto, everything else (the unit tests)
# links the plain machine code and pays no LTO link time.
option(ISC_LTO "LTO for isc-firmware, isc-sim, isc-audit and isc_bench (GCC, optimised builds)" ON)

set(ISC_LTO_ACTIVE OFF)
if(ISC_LTO AND NOT ISC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND
   CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
  set(ISC_LTO_ACTIVE ON)
  # Archives of LTO objects need the plugin-aware ar to index their GIMPLE symbols.
  if(CMAKE_CXX_COMPILER_AR AND CMAKE_CXX_COMPILER_RANLIB)
    set(CMAKE_AR "${CMAKE_CXX_COMPILER_AR}")
    set(CMAKE_RANLIB "${CMAKE_CXX_COMPILER_RANLIB}")
  endif()
  message(STATUS "isc: LTO for the real-time executables")
endif()

function(isc_lto_library target)
  if(ISC_LTO_ACTIVE)
    target_compile_options(${target} PRIVATE -flto=auto -ffat-lto-objects)
  endif()
endfunction()

function(isc_lto_executable target)
  if(ISC_LTO_ACTIVE)
    target_compile_options(${target} PRIVATE -flto=auto)
    # GCC 12's whole-program view re-reports a known false -Wstringop-overflow inside
    # libstdc++'s char_traits (start-up string handling); it is not ours to fix.
    target_link_options(${target} PRIVATE -flto=auto -Wno-stringop-overflow)
  endif()
endfunction()
