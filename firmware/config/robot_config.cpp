#include "firmware/config/robot_config.hpp"

#include <numbers>

namespace isc {
namespace embedded {
extern const char* const default_robot_config;
}

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string keyOf(const ViperParameterError& e) {
  static const std::pair<const char*, const char*> kKeys[] = {
      {"a", "dh.a_m"},          {"d", "dh.d_m"},           {"alpha", "dh.alpha_deg"},
      {"theta_offset", "dh.theta_offset_deg"}, {"flange_d", "dh.flange_d_m"}, {"lower", "limits.lower_deg"},
      {"upper", "limits.upper_deg"}, {"margin", "limits.margin_deg"}};
  for (const auto& [parameter, key] : kKeys) {
    if (e.parameter() == parameter) {
      return e.joint() >= 0 ? std::string(key) + "[" + std::to_string(e.joint()) + "]" : std::string(key);
    }
  }
  return "dh";
}

}  // namespace

ViperModel readViperModel(TomlReader& reader) {
  const ViperParameters p = readViperParameters(reader);
  try {
    return ViperModel(p);
  } catch (const ViperParameterError& e) {
    throw ConfigError(reader.file(), reader.path(keyOf(e)), e.what());
  }
}

ViperParameters readViperParameters(TomlReader& reader) {
  ViperParameters p;
  TomlReader dh = reader.table("dh");
  const auto a = dh.numbers<6>("a_m", {0.0, 5.0});
  const auto d = dh.numbers<6>("d_m", {-5.0, 5.0});
  const auto alpha = dh.numbers<6>("alpha_deg", {-180.0, 180.0});
  const auto offset = dh.numbers<6>("theta_offset_deg", {-360.0, 360.0});
  for (std::size_t i = 0; i < 6; ++i) {
    p.dh[i] = DhRow{a[i], d[i], alpha[i] * kDeg, offset[i] * kDeg};
  }
  p.flange_d = dh.number("flange_d_m", {0.0, 2.0});
  dh.finish();

  TomlReader limits = reader.table("limits");
  const auto lower = limits.numbers<6>("lower_deg", {-540.0, 540.0});
  const auto upper = limits.numbers<6>("upper_deg", {-540.0, 540.0});
  const auto margin = limits.numbers<6>("margin_deg", {0.0, 90.0});
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (lower[k] >= upper[k]) limits.fail("lower_deg[" + std::to_string(i) + "]", "must be below upper_deg");
    if (2.0 * margin[k] >= upper[k] - lower[k]) {
      limits.fail("margin_deg[" + std::to_string(i) + "]", "leaves no usable range");
    }
    p.limits.lower[i] = lower[k] * kDeg;
    p.limits.upper[i] = upper[k] * kDeg;
    p.limits.margin[i] = margin[k] * kDeg;
  }
  limits.finish();
  return p;
}

ViperModel defaultViperModel() {
  TomlReader reader = TomlReader::parse(embedded::default_robot_config, "<embedded config/robot/viper850.toml>");
  ViperModel model = readViperModel(reader);
  reader.finish();
  return model;
}

ViperModel loadViperModel(const std::string& path) {
  TomlReader reader = TomlReader::parseFile(path);
  ViperModel model = readViperModel(reader);
  reader.finish();
  return model;
}

}  // namespace isc
