// Compiled for the baseline x86-64 level whatever ISC_CPU says (cmake/IscBuildInfo.cmake):
// its constructor runs before any code compiled for ISC_CPU can, even static initialisers.
#include "firmware/runtime/cpu_level.hpp"

#include <unistd.h>

#include <cerrno>  // program_invocation_short_name (glibc)
#include <cstdio>
#include <cstdlib>
#include <cstring>

#ifndef ISC_CPU_LEVEL
#define ISC_CPU_LEVEL ""
#endif

namespace isc {
namespace {

// Each level's features over the one below it (GCC's and clang's -march=x86-64-vN), as far
// as __builtin_cpu_supports can tell them.
constexpr const char* kV2[] = {"popcnt", "sse3", "ssse3", "sse4.1", "sse4.2", nullptr};
constexpr const char* kV3[] = {"avx", "avx2", "bmi", "bmi2", "fma", nullptr};
constexpr const char* kV4[] = {"avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl", nullptr};

void append(char* out, std::size_t size, const char* word) noexcept {
  const std::size_t used = std::strlen(out);
  if (used + 1 >= size) return;
  std::snprintf(out + used, size - used, "%s%s", used > 0 ? " " : "", word);
}

[[gnu::constructor(101)]] void refuseAnOlderCpu() noexcept {
  __builtin_cpu_init();
  char missing[160] = "";
  if (missingCpuFeatures(ISC_CPU_LEVEL, hostCpuSupports, missing, sizeof missing) <= 0) return;
  char message[512];
  const int n = std::snprintf(message, sizeof message,
                              "%s: this build is for the %s instruction-set level, and this CPU lacks %s: rebuild "
                              "with -DISC_CPU set to the cell PC's level (docs/timing.md, \"CPU level\")\n",
                              program_invocation_short_name, ISC_CPU_LEVEL, missing);
  if (n > 0) {
    [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, message, static_cast<std::size_t>(n));
  }
  _exit(EXIT_FAILURE);
}

}  // namespace

const char* cpuLevel() noexcept { return ISC_CPU_LEVEL; }

int missingCpuFeatures(const char* level, bool (*supports)(const char*), char* out, std::size_t size) noexcept {
  if (size > 0) out[0] = '\0';
  const char* const* const levels[] = {kV2, kV3, kV4};
  int depth = -1;
  if (std::strcmp(level, "x86-64") == 0) depth = 0;
  if (std::strcmp(level, "x86-64-v2") == 0) depth = 1;
  if (std::strcmp(level, "x86-64-v3") == 0) depth = 2;
  if (std::strcmp(level, "x86-64-v4") == 0) depth = 3;
  if (depth < 0) return -1;
  int count = 0;
  for (int l = 0; l < depth; ++l) {
    for (const char* const* f = levels[l]; *f != nullptr; ++f) {
      if (supports(*f)) continue;
      ++count;
      if (size > 0) append(out, size, *f);
    }
  }
  return count;
}

bool hostCpuSupports(const char* feature) noexcept {
  // __builtin_cpu_supports takes a string literal only.
  if (std::strcmp(feature, "popcnt") == 0) return __builtin_cpu_supports("popcnt");
  if (std::strcmp(feature, "sse3") == 0) return __builtin_cpu_supports("sse3");
  if (std::strcmp(feature, "ssse3") == 0) return __builtin_cpu_supports("ssse3");
  if (std::strcmp(feature, "sse4.1") == 0) return __builtin_cpu_supports("sse4.1");
  if (std::strcmp(feature, "sse4.2") == 0) return __builtin_cpu_supports("sse4.2");
  if (std::strcmp(feature, "avx") == 0) return __builtin_cpu_supports("avx");
  if (std::strcmp(feature, "avx2") == 0) return __builtin_cpu_supports("avx2");
  if (std::strcmp(feature, "bmi") == 0) return __builtin_cpu_supports("bmi");
  if (std::strcmp(feature, "bmi2") == 0) return __builtin_cpu_supports("bmi2");
  if (std::strcmp(feature, "fma") == 0) return __builtin_cpu_supports("fma");
  if (std::strcmp(feature, "avx512f") == 0) return __builtin_cpu_supports("avx512f");
  if (std::strcmp(feature, "avx512bw") == 0) return __builtin_cpu_supports("avx512bw");
  if (std::strcmp(feature, "avx512cd") == 0) return __builtin_cpu_supports("avx512cd");
  if (std::strcmp(feature, "avx512dq") == 0) return __builtin_cpu_supports("avx512dq");
  if (std::strcmp(feature, "avx512vl") == 0) return __builtin_cpu_supports("avx512vl");
  return false;
}

}  // namespace isc
