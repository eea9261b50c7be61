#pragma once
// hal::JointDrives — the six joint drives of one arm on one bus, in cyclic
// synchronous position mode.
#include <array>
#include <cstddef>
#include <cstdint>

#include "control/math/types.hpp"

namespace isc::hal {

inline constexpr std::size_t kJointsPerArm = 6;

enum class DriveStatus : std::uint8_t {
  kDisabled,   ///< powered down or not yet enabled: targets are ignored
  kEnabled,    ///< operation enabled: the drive follows the position target
  kFault,      ///< the drive reports a fault (or an emergency message): needs faultReset()
  kQuickStop,  ///< quick stop active: the drive decelerated and holds
  kLinkLost,   ///< no heartbeat / state from the drive within the link timeout
};

struct JointDriveState {
  double timestamp = 0.0;                      ///< host Clock time the oldest of the drives' latest states arrived (s)
  JointVector position = JointVector::Zero();  ///< measured joint positions (rad)
  JointVector velocity = JointVector::Zero();  ///< measured joint velocities (rad/s)
  /// s: the bus's round trip where it measures one (joint UDP: the worst of its recent echoes);
  /// < 0 while unknown or on a bus without one (CAN).
  double roundTripDelay = -1.0;
  std::array<DriveStatus, kJointsPerArm> status{DriveStatus::kLinkLost, DriveStatus::kLinkLost, DriveStatus::kLinkLost,
                                                DriveStatus::kLinkLost, DriveStatus::kLinkLost, DriveStatus::kLinkLost};

  bool allEnabled() const noexcept {
    for (const DriveStatus s : status) {
      if (s != DriveStatus::kEnabled) return false;
    }
    return true;
  }
};

enum class [[nodiscard]] DriveResult : std::uint8_t {
  kOk,
  kRejected,  ///< invalid argument (non-finite target, out of the drive's count range): nothing sent
  kIoError,   ///< the transport refused a frame/datagram (bus or socket buffer full)
};

/// One bus (one arm). Every call is non-blocking and allocation-free. The state
/// requests (enable, disable, quickStop, faultReset) only record what the host wants;
/// the drive state machines advance on the following read()/writePositionTargets()
/// ticks, and read() reports where each drive actually is.
class JointDrives {
 public:
  virtual ~JointDrives() = default;
  [[nodiscard]] virtual JointDriveState read() noexcept = 0;
  /// Position targets (rad) for the next cycle; ignored by drives not enabled.
  virtual DriveResult writePositionTargets(const JointVector& target) noexcept = 0;
  virtual DriveResult enable() noexcept = 0;
  virtual DriveResult disable() noexcept = 0;
  virtual DriveResult quickStop() noexcept = 0;
  virtual DriveResult faultReset() noexcept = 0;
};

}  // namespace isc::hal
