#include "firmware/sim_setup.hpp"

namespace isc {

static_assert(SimConfig::kMaxVisionFramesInFlight < sim::kVisionInFlight - 1,
              "the simulated cell must hold every frame the config lets be in flight");

sim::SimCellParameters simCellParameters(const SystemConfig& config) {
  const ControllerConfig& c = config.controller;
  const SimConfig& s = config.sim;
  sim::SimCellParameters p;
  p.period = c.period;
  p.gripperArm = c.gripperArm;
  p.cameraArm = c.cameraArm;
  p.flangeToGripper = c.corrector.flangeToGripper;
  p.cameraArmBase = c.cameraArmBase;
  p.flangeToCamera = c.cameraServo.flangeToCamera;
  p.gripperQ0 = s.gripperQ0;
  p.cameraQ0 = s.cameraQ0;
  p.jointTimeConstant = s.jointTimeConstant;
  p.baseToObject = s.baseToObject;
  p.visionRate = s.visionRate;
  p.visionLatency = s.visionLatency;
  p.visionPositionNoise = s.visionPositionNoise;
  p.visionAngleNoise = s.visionAngleNoise;
  p.seed = s.seed;
  p.deviceMass = s.deviceMass;
  p.deviceFriction = s.deviceFriction;
  p.handStiffness = s.handStiffness;
  p.handDamping = s.handDamping;
  p.couplingAtDevice = c.couplingAtDevice;
  p.coupling = c.master;
  p.pspm = c.pspm;  // PSPM runs on p.coupling at p.period
  return p;
}

namespace {

class SimulatedCell final : public DeviceSet {
 public:
  explicit SimulatedCell(const SystemConfig& config) : cell_(simCellParameters(config), hand_) {}
  hal::Devices devices() noexcept override { return cell_.devices(); }
  void afterTick() noexcept override { cell_.advance(sim::SimFaults{}); }

 private:
  sim::RestingHand hand_;
  sim::SimCell cell_;
};

}  // namespace

std::unique_ptr<DeviceSet> openSimulatedCell(const SystemConfig& config) {
  return std::make_unique<SimulatedCell>(config);
}

}  // namespace isc
