// libFuzzer harness: the isc-sim scenario parser (tools/sim/scenario.hpp, parseScenario).
// Any input must either parse or throw a std::exception (isc::ConfigError). `system`
// paths resolve against the repository's config/ directory (so `system = "sim.toml"` loads the real one).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include "tests/fuzz/fuzz_toml_common.hpp"
#include "tools/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (!isc::fuzz::tomlInputAllowed(text)) return 0;
  try {
    const isc::Scenario scenario = isc::parseScenario(text, "<fuzz>", ISC_SOURCE_DIR "/config");
    (void)scenario;
  } catch (const std::exception&) {
  }
  return 0;
}
