#pragma once
// The device set one firmware loop runs on: what a composition root hands the loop (the
// real drivers on the cell, the simulated cell, mocks in tests).
#include "hal/clock.hpp"
#include "hal/haptic_device.hpp"
#include "hal/joint_drives.hpp"
#include "hal/vision_pose_source.hpp"

namespace isc::hal {

struct Devices {
  HapticDevice& haptic;
  JointDrives& gripperArm;
  JointDrives& cameraArm;
  VisionPoseSource& vision;
  const Clock& clock;
};

}  // namespace isc::hal
