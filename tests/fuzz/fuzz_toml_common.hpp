#pragma once
// Shared guard for the TOML harnesses (system config, robot model, scenario).
//
// The loaders resolve `robot = "..."` and `system = "..."` against a directory and open
// the file: with fuzzed text that can name any file. Reading /dev/zero, a FIFO or
// /proc/self/... would turn into an endless read or an OOM that says nothing about the
// parser, so inputs that could spell such a path are skipped. Regular files under the
// repository (the config/ tree the harness passes as directory) stay reachable, which
// is how a seed reaches the nested robot/system loaders.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace isc::fuzz {

inline constexpr std::size_t kMaxTomlInput = 64 * 1024;

inline bool tomlInputAllowed(std::string_view text) {
  if (text.size() > kMaxTomlInput) return false;
  for (const std::string_view bad : {"/dev", "/proc", "/sys", "/run", "..", "\\u", "\\U", "\\x"}) {
    if (text.find(bad) != std::string_view::npos) return false;
  }
  return true;
}

}  // namespace isc::fuzz
