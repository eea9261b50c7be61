#include "firmware/config/config_error.hpp"

namespace isc {

ConfigError::ConfigError(std::string file, std::string key, const std::string& problem)
    : std::runtime_error(file + ": " + (key.empty() ? std::string() : key + ": ") + problem),
      file_(std::move(file)),
      key_(std::move(key)) {}

}  // namespace isc
