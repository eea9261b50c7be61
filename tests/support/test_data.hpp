#pragma once
#include <random>
#include <string>
#include <vector>

#include "control/robot/viper_model.hpp"

namespace isc::test {

/// Path of a file under tests/data/.
std::string dataPath(const std::string& name);

/// Rows of a numeric CSV with a header line (header returned in `header`).
std::vector<std::vector<double>> readCsv(const std::string& path, std::vector<std::string>* header = nullptr);

/// The Viper S850 model with the parameters of config/robot/viper850.toml, built
/// without the config loader so control tests depend on control alone.
ViperModel viper850();

/// Joints drawn uniformly within the hard limits.
inline JointVector randomWithinLimits(const JointLimits& lim, std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(lim.lower[i], lim.upper[i])(rng);
  return q;
}

}  // namespace isc::test
