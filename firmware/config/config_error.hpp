#pragma once
#include <stdexcept>
#include <string>

namespace isc {

/// A configuration that cannot be used: names the file, the key (dotted path) and
/// what is wrong with it. Thrown only at start-up, before any device is enabled.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key, const std::string& problem);

  const std::string& file() const noexcept { return file_; }
  const std::string& key() const noexcept { return key_; }

 private:
  std::string file_;
  std::string key_;
};

}  // namespace isc
