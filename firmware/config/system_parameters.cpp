// The declarations of the firmware's own tables (the control ones sit beside their
// structs in control/): docs/configuration.md is generated from them.
#include "firmware/config/system_config.hpp"

namespace isc {

ParameterList<EstimatorParameters> EstimatorParameters::parameters() {
  using P = EstimatorParameters;
  static constexpr Parameter<P> kList[] = {
      {"time_constant_s", &P::timeConstant, "s", Interval::closed(1e-4, 10.0), 1.0,
       "first-order filter on bT_o: vision noise must not shake the target"},
      {"max_jump_m", &P::maxJump, "m", Interval::closed(1e-4, 10.0), 1.0,
       "an estimate farther than this from the filtered one is rejected (10 in a row are followed)"},
      {"settle_frames", &P::settleFrames, "", Interval::closed(1, 1000), 1.0,
       "frames averaged into the first estimate before the trajectory is planned from it"},
  };
  return kList;
}

ParameterList<RealtimeConfig> RealtimeConfig::parameters() {
  using P = RealtimeConfig;
  static constexpr Parameter<P> kList[] = {
      {"enabled", &P::enabled, "", Interval::closed(0, 1), 1.0, "mlockall, prefaulted stack, SCHED_FIFO, affinity"},
      {"priority", &P::priority, "", Interval::closed(1, 99), 1.0, "SCHED_FIFO priority"},
      {"cpu", &P::cpu, "", Interval::closed(-1, 1023), 1.0, "the CPU the loop is pinned to (−1: none)"},
      {"require_preempt_rt", &P::requirePreemptRt, "", Interval::closed(0, 1), 1.0,
       "production: refuse to start without PREEMPT_RT, memlock and rtprio"},
      {"allow_refused", &P::allowRefused, "", Interval::closed(0, 1), 1.0,
       "hal = \"hardware\": accept a refused mlockall, SCHED_FIFO or affinity (a bench); otherwise a start-up error"},
  };
  return kList;
}

ParameterList<TelemetryConfig> TelemetryConfig::parameters() {
  using P = TelemetryConfig;
  static constexpr Parameter<P> kList[] = {
      {"enabled", &P::enabled, "", Interval::closed(0, 1), 1.0, "publish the telemetry ring"},
      {"shm_name", &P::shmName, "", Interval::closed(0, 0), 1.0, "the ring's POSIX shared-memory name"},
      {"shm_group", &P::shmGroup, "", Interval::closed(0, 0), 1.0, "the ring's group (isc-record's; empty: the firmware's own)"},
      {"black_box_s", &P::blackBoxSeconds, "s", Interval::closed(0.1, 600.0), 1.0, "ring capacity: the black box holds this much"},
  };
  return kList;
}

ParameterList<SimConfig> SimConfig::parameters() {
  using P = SimConfig;
  static constexpr Parameter<P> kList[] = {
      {"gripper_q0_rad", &P::gripperQ0, "rad", Interval::closed(-10.0, 10.0), 1.0, "the gripper arm's joints at start"},
      {"camera_q0_rad", &P::cameraQ0, "rad", Interval::closed(-10.0, 10.0), 1.0, "the camera arm's joints at start"},
      {"vision_rate_hz", &P::visionRate, "Hz", Interval::closed(1.0, 1000.0), 1.0, "the simulated camera's frame rate"},
      {"vision_latency_s", &P::visionLatency, "s", Interval::closed(0.0, 1.0), 1.0, "from capture to the poses' arrival"},
      {"vision_position_noise_m", &P::visionPositionNoise, "m", Interval::closed(0.0, 0.1), 1.0,
       "σ per axis of the ideal tracker's positions (seeded)"},
      {"vision_angle_noise_rad", &P::visionAngleNoise, "rad", Interval::closed(0.0, 0.5), 1.0,
       "σ per axis of its rotation vectors (seeded)"},
      {"joint_time_constant_s", &P::jointTimeConstant, "s", Interval::closed(1e-4, 1.0), 1.0,
       "first-order position loop of the simulated drives"},
      {"device_mass", &P::deviceMass, "kg, kg·m²", Interval::closed(1e-3, 100.0), 1.0, "the haptic device's mass on its 4 DOFs"},
      {"device_friction", &P::deviceFriction, "N·s/m, N·m·s/rad", Interval::closed(0.0, 1e3), 1.0, "and its viscous friction"},
      {"hand_stiffness", &P::handStiffness, "N/m, N·m/rad", Interval::closed(0.0, 1e5), 1.0, "the operator's grip: stiffness"},
      {"hand_damping", &P::handDamping, "N·s/m, N·m·s/rad", Interval::closed(0.0, 1e4), 1.0, "and damping"},
      {"device_travel", &P::deviceTravel, "m, rad", Interval::closed(1e-3, 10.0), 1.0, "the device's travel: λ = ±1 at full travel"},
  };
  return kList;
}

ParameterList<UdpEndpointConfig> UdpEndpointConfig::parameters() {
  using P = UdpEndpointConfig;
  static constexpr Parameter<P> kList[] = {
      {"local_address", &P::localAddress, "", Interval::closed(0, 0), 1.0,
       "the address to bind (never a wildcard unless written)"},
      {"local_port", &P::localPort, "", Interval::closed(0, 65535), 1.0, "the port to bind (0: any)"},
      {"link_timeout_ms", &P::linkTimeout, "ms", Interval::closed(1.0, 10000.0), 1e-3, "silence after which the link is lost"},
  };
  return kList;
}

}  // namespace isc
