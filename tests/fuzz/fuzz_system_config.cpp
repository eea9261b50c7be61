// libFuzzer harness: the system configuration loader (firmware/config/system_config.hpp,
// parseSystemConfig). Any input must either parse or throw a std::exception
// (isc::ConfigError); a crash, sanitizer report, leak or abort is a finding.
// Relative robot paths resolve against the repository's config/ directory.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include "firmware/config/system_config.hpp"
#include "tests/fuzz/fuzz_toml_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (!isc::fuzz::tomlInputAllowed(text)) return 0;
  try {
    const isc::SystemConfig config = isc::parseSystemConfig(text, "<fuzz>", ISC_SOURCE_DIR "/config");
    (void)config;
  } catch (const std::exception&) {
  }
  return 0;
}
