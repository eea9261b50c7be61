# Warnings live on an interface target applied to our own code only, so that
# GoogleTest, Eigen and toml++ headers (included as SYSTEM) never break -Werror.
add_library(isc_warnings INTERFACE)
target_compile_options(isc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  $<$<BOOL:${ISC_WERROR}>:-Werror>
  # Below AVX, GCC warns that a simd::Double4 (control/math/simd.hpp) passed by value would
  # be passed differently by another ISA level: every function that takes one is inline,
  # within one binary, so no call ever crosses that boundary.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-psabi>)
install(TARGETS isc_warnings EXPORT iscTargets)
