#pragma once
// hal::VisionPoseSource — the latest poses measured by the ViSP tracking process
// (~30 Hz), camera frame c, object frame o, gripper frame g.
#include <cstdint>

#include "control/math/types.hpp"

namespace isc::hal {

enum class PoseQuality : std::uint8_t {
  ok,        ///< tracked
  degraded,  ///< tracked with low confidence (partial occlusion, few features)
  lost,      ///< not tracked: the pose is the last estimate and must not be used
};

struct VisionSample {
  Pose cTo{};                  ///< object pose in the camera frame (m)
  Pose cTg{};                  ///< gripper pose in the camera frame (m)
  double captureTime = 0.0;    ///< image capture time on the host Clock (s)
  std::uint64_t sequence = 0;  ///< writer's sample counter, strictly increasing per writer session
  PoseQuality cToQuality = PoseQuality::lost;
  PoseQuality cTgQuality = PoseQuality::lost;
};

enum class VisionReadStatus : std::uint8_t {
  newSample,     ///< sample is new since the previous call and passed validation
  noNewSample,   ///< the writer has published nothing new; sample is the previous one
  inconsistent,  ///< the writer kept the record busy (or torn) for every bounded retry
  invalid,       ///< a consistent record failed validation (magic, version, checksum, finite, unit quaternion)
  noSample,      ///< nothing valid was ever read
  untrusted,     ///< the segment is not the configured writer's (owner, group, mode) or was truncated: nothing read
};

struct VisionReading {
  VisionReadStatus status = VisionReadStatus::noSample;
  VisionSample sample{};  ///< the last sample that passed validation (meaningful unless noSample)
};

/// Non-blocking, allocation-free, no system call per latest().
class VisionPoseSource {
 public:
  virtual ~VisionPoseSource() = default;
  [[nodiscard]] virtual VisionReading latest() noexcept = 0;
};

}  // namespace isc::hal
