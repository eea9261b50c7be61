#pragma once
// The x86-64 instruction-set level the binaries were compiled for (-DISC_CPU, docs/timing.md
// "CPU level") and the check that this CPU has it. The check runs before main, from code
// compiled for the baseline level, so an older CPU gets a message naming what it lacks
// instead of a SIGILL somewhere in the first tick.
#include <cstddef>

namespace isc {

/// ISC_CPU as configured ("x86-64-v3", "x86-64", "native", …); "" for the compiler's default.
const char* cpuLevel() noexcept;

/// The features of `level` that `supports` denies, space-separated into `out` (always
/// terminated); returns how many, or -1 when `level` is not one of x86-64, x86-64-v2,
/// x86-64-v3, x86-64-v4 (nothing is checked then: a CPU name or "native" is the
/// integrator's own statement about the cell PC). `supports` gets one of the names
/// __builtin_cpu_supports knows.
int missingCpuFeatures(const char* level, bool (*supports)(const char* feature), char* out, std::size_t size) noexcept;

/// __builtin_cpu_supports for the feature names missingCpuFeatures passes.
bool hostCpuSupports(const char* feature) noexcept;

}  // namespace isc
