# Warnings live on an interface target applied to our own code only, so that
# GoogleTest, Eigen and toml++ headers (included as SYSTEM) never break -Werror.
add_library(isc_warnings INTERFACE)
target_compile_options(isc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  $<$<BOOL:${ISC_WERROR}>:-Werror>)
install(TARGETS isc_warnings EXPORT iscTargets)
