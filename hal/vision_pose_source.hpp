#pragma once
// hal::VisionPoseSource — the latest poses measured by the ViSP tracking process
// (~30 Hz), camera frame c, object frame o, gripper frame g.
#include <cstdint>

#include "control/math/types.hpp"

namespace isc::hal {

enum class PoseQuality : std::uint8_t {
  kOk,        ///< tracked
  kDegraded,  ///< tracked with low confidence (partial occlusion, few features)
  kLost,      ///< not tracked: the pose is the last estimate and must not be used
};

struct VisionSample {
  Pose cTo{};                  ///< object pose in the camera frame (m)
  Pose cTg{};                  ///< gripper pose in the camera frame (m)
  double captureTime = 0.0;    ///< image capture time on the host Clock (s)
  std::uint64_t sequence = 0;  ///< writer's sample counter, strictly increasing per writer session
  PoseQuality cToQuality = PoseQuality::kLost;
  PoseQuality cTgQuality = PoseQuality::kLost;
};

enum class VisionReadStatus : std::uint8_t {
  kNewSample,     ///< sample is new since the previous call and passed validation
  kNoNewSample,   ///< the writer has published nothing new; sample is the previous one
  kInconsistent,  ///< the writer kept the record busy (or torn) for every bounded retry
  kInvalid,       ///< a consistent record failed validation (magic, version, checksum, finite, unit quaternion)
  kNoSample,      ///< nothing valid was ever read
  kUntrusted,     ///< the segment is not the configured writer's (owner, group, mode) or was truncated: nothing read
};

struct VisionReading {
  VisionReadStatus status = VisionReadStatus::kNoSample;
  VisionSample sample{};  ///< the last sample that passed validation (meaningful unless noSample)
};

/// Non-blocking, allocation-free, no system call per latest().
class VisionPoseSource {
 public:
  virtual ~VisionPoseSource() = default;
  [[nodiscard]] virtual VisionReading latest() noexcept = 0;
};

}  // namespace isc::hal
