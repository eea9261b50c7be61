// libFuzzer harness: the robot model loader (firmware/config/robot_config.hpp):
// TomlReader::parse + readViperModel + finish(), as loadViperModel does. Any input must
// either give a model or throw a std::exception (isc::ConfigError).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include "firmware/config/robot_config.hpp"
#include "tests/fuzz/fuzz_toml_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (text.size() > isc::fuzz::kMaxTomlInput) return 0;
  try {
    isc::TomlReader reader = isc::TomlReader::parse(text, "<fuzz>");
    const isc::ViperModel model = isc::readViperModel(reader);
    reader.finish();
    (void)model;
  } catch (const std::exception&) {
  }
  return 0;
}
