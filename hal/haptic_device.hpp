#pragma once
// hal::HapticDevice — the operator's Virtuose 6D, reduced to the 4 DOFs the
// shared-control law uses.
//
// DOF layout of y (the master position, paper eq. 14):
//   y[0], y[1], y[2]: handle translation along the device base x, y, z axes (m) —
//                     the three commands that reshape the trajectory;
//   y[3]:             handle rotation about the device base z axis (rad) — the
//                     command along the trajectory (u).
// The two remaining rotations (about x and y) are not read nor commanded by the
// firmware: the device side (Haption controller or the bundled simulator) holds them
// at zero with a stiff software spring, so the handle cannot drift in them.
#include <cstdint>

#include <Eigen/Core>

namespace isc::hal {

inline constexpr int kHapticDofs = 4;
using HapticVector = Eigen::Matrix<double, kHapticDofs, 1>;

enum class HapticLinkStatus : std::uint8_t {
  kOk,        ///< fresh state received within the link timeout
  kLinkLost,  ///< no valid state for longer than the link timeout (or never)
  kFault,     ///< the device reports a fault (amplifiers off, calibration lost, …)
};

struct HapticButtons {
  bool deadman = false;  ///< operator presence / enable switch: forces are applied only while held
  bool estop = false;    ///< the device's emergency-stop button is pressed (true = stop)
};

struct HapticState {
  HapticVector position = HapticVector::Zero();  ///< y: m, m, m, rad (layout above)
  HapticVector velocity = HapticVector::Zero();  ///< dy/dt: m/s, m/s, m/s, rad/s
  double timestamp = 0.0;                        ///< host Clock time the state was received (s)
  std::uint64_t sequence = 0;                    ///< sequence number of the accepted device datagram
  HapticLinkStatus status = HapticLinkStatus::kLinkLost;
  HapticButtons buttons{};
  /// Round-trip delay of the link (s): from a command leaving the PC to the device state
  /// that answers it arriving, measured on the host clock; negative while unknown (no
  /// answer yet). The passivity of the haptic loop holds only below a bound (docs/safety.md).
  double roundTripDelay = -1.0;
};

struct HapticCommand {
  HapticVector force = HapticVector::Zero();  ///< tau: N, N, N, Nm on the 4 DOFs (layout above)
  /// false: the device must apply no force at all, whatever `force` says (stopping, safe stop).
  bool forcesEnabled = true;
  /// ψ = K_M⁻¹ f: the set-point of the coupling spring (m, m, m, rad), for a device end that
  /// renders the coupling and its PSPM on its own samples (docs/haptics.md); such a device
  /// ignores `force`. A device end that only applies forces ignores it.
  HapticVector setPoint = HapticVector::Zero();
};

enum class [[nodiscard]] HapticWriteResult : std::uint8_t {
  kOk,
  kRejected,  ///< a non-finite force: nothing was sent
  kIoError,   ///< the transport refused the command (e.g. socket buffer full)
};

/// One device. read() and write() are non-blocking, allocation-free and called once
/// per tick: read() → step → write().
class HapticDevice {
 public:
  virtual ~HapticDevice() = default;
  [[nodiscard]] virtual HapticState read() noexcept = 0;
  virtual HapticWriteResult write(const HapticCommand& command) noexcept = 0;
};

}  // namespace isc::hal
