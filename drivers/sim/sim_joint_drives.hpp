#pragma once
// Simulated arm drives: per joint a first-order position loop with a velocity
// limit, q' = clamp((q_target - q) / tau, -v_max, v_max), integrated by step(dt).
// State requests take effect at the next step(), like a real bus one cycle later.
#include <algorithm>
#include <cmath>

#include "hal/joint_drives.hpp"

namespace isc::sim {

struct SimJointDrivesParams {
  double timeConstant = 0.02;  ///< tau of the position loop (s), > 0
  double maxVelocity = 2.0;    ///< |q'| bound per joint (rad/s), > 0
};

class SimJointDrives final : public hal::JointDrives {
 public:
  explicit SimJointDrives(const SimJointDrivesParams& params = {}, const JointVector& q0 = JointVector::Zero()) noexcept
      : params_(params), position_(q0), target_(q0) {
    status_.fill(hal::DriveStatus::kDisabled);
  }

  hal::JointDriveState read() noexcept override {
    hal::JointDriveState s;
    s.timestamp = time_;
    s.position = position_;
    s.velocity = velocity_;
    for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) s.status[j] = linkLost_ ? hal::DriveStatus::kLinkLost : status_[j];
    return s;
  }
  hal::DriveResult writePositionTargets(const JointVector& target) noexcept override {
    if (!target.allFinite()) return hal::DriveResult::kRejected;
    target_ = target;
    return hal::DriveResult::kOk;
  }
  hal::DriveResult enable() noexcept override { return request(Request::kEnable); }
  hal::DriveResult disable() noexcept override { return request(Request::kDisable); }
  hal::DriveResult quickStop() noexcept override { return request(Request::kQuickStop); }
  hal::DriveResult faultReset() noexcept override { return request(Request::kFaultReset); }

  /// Advance the drives by dt (s).
  void step(double dt) noexcept {
    time_ += dt;
    for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) {
      hal::DriveStatus& s = status_[j];
      switch (request_) {
        case Request::kEnable:
          if (s == hal::DriveStatus::kDisabled) s = hal::DriveStatus::kEnabled;
          break;
        case Request::kDisable:
          if (s != hal::DriveStatus::kFault) s = hal::DriveStatus::kDisabled;
          break;
        case Request::kQuickStop:
          if (s == hal::DriveStatus::kEnabled) s = hal::DriveStatus::kQuickStop;
          break;
        case Request::kFaultReset:
          if (s == hal::DriveStatus::kFault) s = hal::DriveStatus::kDisabled;
          break;
        case Request::kNone: break;
      }
      const auto i = static_cast<Eigen::Index>(j);
      double v = 0.0;
      if (s == hal::DriveStatus::kEnabled) {
        v = std::clamp((target_[i] - position_[i]) / params_.timeConstant, -params_.maxVelocity, params_.maxVelocity);
      }
      velocity_[i] = v;
      position_[i] += v * dt;
      if (s != hal::DriveStatus::kEnabled) target_[i] = position_[i];  // no jump on the next enable
    }
    request_ = Request::kNone;
  }

  void injectFault(std::size_t joint) noexcept { status_[joint] = hal::DriveStatus::kFault; }
  const JointVector& position() const noexcept { return position_; }
  hal::DriveStatus status(std::size_t joint) const noexcept { return status_[joint]; }
  void setLinkLost(bool lost) noexcept { linkLost_ = lost; }

 private:
  enum class Request { kNone, kEnable, kDisable, kQuickStop, kFaultReset };
  hal::DriveResult request(Request r) noexcept {
    request_ = r;
    return hal::DriveResult::kOk;
  }

  SimJointDrivesParams params_;
  JointVector position_;
  JointVector target_;
  JointVector velocity_ = JointVector::Zero();
  std::array<hal::DriveStatus, hal::kJointsPerArm> status_{};
  Request request_ = Request::kNone;
  double time_ = 0.0;
  bool linkLost_ = false;
};

}  // namespace isc::sim
