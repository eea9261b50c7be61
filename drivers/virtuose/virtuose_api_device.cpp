// Compiled only when CMake found the VirtuoseAPI (ISC_WITH_VIRTUOSE_API=ON).
#include "drivers/virtuose/virtuose_api_device.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if __has_include(<virtuoseAPI.h>)
#include <virtuoseAPI.h>
#else
#include <VirtuoseAPI.h>
#endif

namespace isc::drivers {

namespace {
VirtContext vc(void* p) {
  return static_cast<VirtContext>(p);
}

[[noreturn]] void fail(VirtContext c, const std::string& what) {
  const int code = c != nullptr ? virtGetErrorCode(c) : virtGetErrorCode(nullptr);
  const char* msg = virtGetErrorMessage(code);
  throw std::runtime_error("VirtuoseAPI: " + what + ": " + (msg != nullptr ? msg : "unknown error"));
}
}  // namespace

VirtuoseApiDevice::VirtuoseApiDevice(const VirtuoseApiConfig& config, const hal::Clock& clock)
    : config_(config), clock_(clock) {
  // Before the device is opened: a bad coupling is a configuration error, not a powered handle.
  if (config.couplingAtDevice) deviceCoupling_.emplace(config.coupling, config.timeStep, config.pspm);
  VirtContext c = virtOpen(config.address.c_str());
  if (c == nullptr) fail(nullptr, "virtOpen(" + config.address + ")");
  context_ = c;
  if (virtSetIndexingMode(c, INDEXING_ALL) != 0) fail(c, "virtSetIndexingMode");
  if (virtSetForceFactor(c, 1.0f) != 0 || virtSetSpeedFactor(c, 1.0f) != 0) fail(c, "force/speed factor");
  if (virtSetTimeStep(c, static_cast<float>(config.timeStep)) != 0) fail(c, "virtSetTimeStep");
  if (virtSetCommandType(c, COMMAND_TYPE_IMPEDANCE) != 0) fail(c, "virtSetCommandType(IMPEDANCE)");
  if (virtSetPowerOn(c, 1) != 0) fail(c, "virtSetPowerOn");
  if (virtStartLoop(c) != 0) fail(c, "virtStartLoop");
}

VirtuoseApiDevice::~VirtuoseApiDevice() {
  if (context_ != nullptr) {
    virtStopLoop(vc(context_));
    virtSetPowerOn(vc(context_), 0);
    virtClose(vc(context_));
  }
}

hal::HapticState VirtuoseApiDevice::read() noexcept {
  hal::HapticState s;
  s.timestamp = clock_.now();
  float pose[7] = {};   // x y z (m), qx qy qz qw
  float speed[6] = {};  // vx vy vz (m/s), wx wy wz (rad/s)
  int deadman = 0;
  int estop = 0;
  int error = 0;
  VirtContext c = vc(context_);
  if (virtGetPosition(c, pose) != 0 || virtGetSpeed(c, speed) != 0 || virtGetDeadMan(c, &deadman) != 0 ||
      virtGetEmergencyStop(c, &estop) != 0) {
    s.status = hal::HapticLinkStatus::kLinkLost;
    sampleValid_ = false;  // the coupling renders nothing on a sample it does not have
    resynchronise_ = true;
    return s;
  }
  virtGetError(c, &error);
  // Rotation vector of the handle (small angles about x, y are held near 0).
  const double qw = pose[6];
  const double qx = pose[3];
  const double qy = pose[4];
  const double qz = pose[5];
  const double vnorm = std::sqrt(qx * qx + qy * qy + qz * qz);
  const double angle = 2.0 * std::atan2(vnorm, qw);
  const double k = vnorm > 1e-12 ? angle / vnorm : 2.0;
  for (int i = 0; i < 3; ++i) {
    heldAngles_[static_cast<std::size_t>(i)] = k * double{pose[3 + i]};
    heldRates_[static_cast<std::size_t>(i)] = speed[3 + i];
  }
  for (int i = 0; i < 3; ++i) {
    s.position[i] = pose[i];
    s.velocity[i] = speed[i];
  }
  s.position[3] = heldAngles_[2];
  s.velocity[3] = speed[5];
  s.buttons.deadman = deadman != 0;
  s.buttons.estop = estop != 0;
  for (int i = 0; i < 4; ++i) sampled_[static_cast<std::size_t>(i)] = s.position[i];
  sampleValid_ = s.position.allFinite();
  deadman_ = s.buttons.deadman && !s.buttons.estop;
  s.sequence = ++reads_;
  s.status = error != 0 ? hal::HapticLinkStatus::kFault : hal::HapticLinkStatus::kOk;
  return s;
}

hal::HapticWriteResult VirtuoseApiDevice::write(const hal::HapticCommand& command) noexcept {
  if (!command.force.allFinite()) return hal::HapticWriteResult::kRejected;
  hal::HapticVector force = command.force;
  if (deviceCoupling_) {
    if (!command.setPoint.allFinite()) return hal::HapticWriteResult::kRejected;
    const MasterVector y(sampled_[0], sampled_[1], sampled_[2], sampled_[3]);
    // Same process, same tick: the command is always fresh; the sample must be this tick's.
    // The first sample, and the first after a failed read, only resynchronises the damper's
    // backward difference (no force for that period): across a gap it would read the handle's
    // travel over the gap as one period's, a damping kick up to the force limit.
    const bool enabled =
        DeviceCoupling::enabledAtDevice(sampleValid_ && !resynchronise_, command.forcesEnabled, deadman_);
    force = deviceCoupling_->step(y, command.setPoint, enabled);
    if (sampleValid_) resynchronise_ = false;
  } else if (!command.forcesEnabled) {
    force.setZero();
  }
  float wrench[6] = {};
  for (int i = 0; i < 3; ++i) {
    wrench[i] = static_cast<float>(std::clamp(force[i], -config_.maxForce, config_.maxForce));
  }
  for (std::size_t i = 0; i < 2; ++i) {  // software hold of the two unused rotations
    const double tau = -config_.holdStiffness * heldAngles_[i] - config_.holdDamping * heldRates_[i];
    wrench[3 + i] = static_cast<float>(std::clamp(tau, -config_.maxTorque, config_.maxTorque));
  }
  wrench[5] = static_cast<float>(std::clamp(force[3], -config_.maxTorque, config_.maxTorque));
  return virtSetForce(vc(context_), wrench) == 0 ? hal::HapticWriteResult::kOk : hal::HapticWriteResult::kIoError;
}

}  // namespace isc::drivers
