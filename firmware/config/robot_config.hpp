#pragma once
#include <string>

#include "control/robot/viper_model.hpp"
#include "firmware/config/toml_reader.hpp"

namespace isc {

/// Reads a Viper model ([dh] and [limits] tables) from `reader`; ConfigError names
/// the key, also for a model the closed-form IK cannot handle.
ViperParameters readViperParameters(TomlReader& reader);

/// readViperParameters, then the model's own structural checks (as ConfigError).
ViperModel readViperModel(TomlReader& reader);

/// The Viper model of config/robot/viper850.toml, compiled into the binary.
ViperModel defaultViperModel();

/// A Viper model from a TOML file holding [dh] and [limits].
ViperModel loadViperModel(const std::string& path);

}  // namespace isc
