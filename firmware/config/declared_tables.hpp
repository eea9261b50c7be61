#pragma once
// Every table of declared parameters (control/parameters/parameter.hpp) and the struct of
// a SystemConfig it sets: the reader (system_config.cpp) and the reference page
// (config_reference.cpp, `isc-firmware --config-reference`) both walk this one list.
#include <string_view>
#include <type_traits>
#include <variant>

#include "firmware/config/system_config.hpp"
#include "firmware/config/toml_reader.hpp"

namespace isc {

template <typename Config, typename F>
void forEachDeclaredTable(Config& c, F&& f) {
  auto& cc = c.controller;
  f("realtime", c.realtime, RealtimeConfig::parameters());
  f("camera_servo", cc.cameraServo, CameraServoParameters::parameters());
  f("estimator", cc.estimator, EstimatorParameters::parameters());
  f("trajectory", cc.trajectory, TrajectoryParameters::parameters());
  f("corrector", cc.corrector, CorrectorParameters::parameters());
  f("costs.joint_limits", cc.costs.joint_limits, JointLimitCostParameters::parameters());
  f("costs.singularity", cc.costs.singularity, SingularityCostParameters::parameters());
  f("costs.collision", cc.costs.collision, CollisionCostParameters::parameters());
  f("haptics", cc.master, MasterCouplingParameters::parameters());
  f("cue", cc.cue, ForceCueParameters::parameters());
  f("pspm", cc.pspm, PspmParameters::parameters());
  f("safety", c.safety, SafetyParameters::parameters());
  f("safety", c.safety.stop, StopTimeouts::parameters());
  f("telemetry", c.telemetry, TelemetryConfig::parameters());
  f("sim", c.sim, SimConfig::parameters());
  f("hardware.haptic", c.hardware.haptic, UdpEndpointConfig::parameters());
  f("hardware.gripper_arm.udp", c.hardware.gripperArm.udp, UdpEndpointConfig::parameters());
  f("hardware.camera_arm.udp", c.hardware.cameraArm.udp, UdpEndpointConfig::parameters());
}

/// Reads every declared parameter of one struct that the table has (all of them when the
/// reader requires every key), checked against its declared range, into its member.
template <typename S>
void readParameters(TomlReader& t, S& s, ParameterList<S> list) {
  for (const Parameter<S>& p : list) {
    if (!t.wants(p.key)) continue;  // absent: the member keeps its value (its initialiser)
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(s.*m)>;
          if constexpr (std::is_same_v<T, double>) {
            s.*m = t.number(p.key, p.range) * p.scale;
          } else if constexpr (std::is_same_v<T, int>) {
            s.*m = static_cast<int>(t.integer(p.key, static_cast<long>(p.range.min), static_cast<long>(p.range.max)));
          } else if constexpr (std::is_same_v<T, bool>) {
            s.*m = t.boolean(p.key);
          } else if constexpr (std::is_same_v<T, std::string>) {
            s.*m = t.string(p.key);
          } else {
            const auto v = t.numbers(p.key, static_cast<std::size_t>(T::RowsAtCompileTime), p.range);
            for (int i = 0; i < T::RowsAtCompileTime; ++i) (s.*m)[i] = v[static_cast<std::size_t>(i)] * p.scale;
          }
        },
        p.member);
  }
}

/// The declared parameters of the table called `name` in a SystemConfig.
inline void readDeclaredTable(TomlReader& t, std::string_view name, SystemConfig& c) {
  forEachDeclaredTable(c, [&](std::string_view table, auto& s, auto list) {
    if (table == name) readParameters(t, s, list);
  });
}

}  // namespace isc
