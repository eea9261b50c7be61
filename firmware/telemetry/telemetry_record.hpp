#pragma once
// One tick of telemetry: what integrators' scripts read from telemetry.csv. The column
// names are a contract (issue "simulated cell"): add columns at the end, never rename.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace isc {

/// Fault codes in the `fault` column (0 = none). Documented in docs/telemetry.md.
enum class FaultCode : std::uint16_t {
  kNone = 0,
  kVisionStale = 1,        ///< no new vision pose for the freeze timeout: edits and motion frozen
  kVisionLost = 2,         ///< vision stale beyond the stop timeout: arms stopped
  kHapticLinkLost = 3,     ///< no haptic datagram within its timeout: force zeroed, slave held
  kDeadmanReleased = 4,    ///< operator let go of the enable button: force zeroed, slave held
  kDriveFault = 5,         ///< a drive reported a fault, EMCY or following error: quick stop
  kDriveLinkLost = 6,      ///< heartbeat or datagrams from a drive lost: quick stop
  kNonFiniteInput = 7,     ///< NaN/Inf in an input: input rejected, last good value held
  kOutputRejected = 8,     ///< a command beyond limits or a jump: clamped or held
  kDeadlineMisses = 9,     ///< too many consecutive missed deadlines: safe stop
  kEStop = 10,             ///< e-stop input: safe stop until an explicit reset
  kLoopStall = 11,         ///< the loop did not run for longer than stall_limit_ms: safe stop
  kVisionBadTimestamp = 12,  ///< a vision capture time in the future or too old: sample rejected
  kHapticDelay = 13,       ///< the haptic link's round-trip delay beyond its bound: force zeroed, slave held
  kWriteFailed = 14,       ///< a HAL write or state request failed; persistent: safe stop
  kVisionUntrusted = 15,   ///< the vision segment is not the configured writer's, or was truncated
  kTelemetryLost = 16,     ///< the telemetry ring became unusable (truncated under the firmware)
  kDriveDelay = 17,        ///< a joint-UDP drive link's round trip beyond its bound: safe stop
};
inline constexpr int kFaultCodeCount = 18;

/// The fault's name in docs/telemetry.md and summary.json ("vision_stale", …).
const char* faultName(FaultCode code) noexcept;

struct TelemetryRecord {
  std::uint64_t tick = 0;
  double t = 0.0;  ///< s since start
  double u = 0.0;
  std::array<double, 3> lambda{};
  double lambda_u = 0.0;
  std::array<double, 3> f{};  ///< N
  double H = 0.0, H_JL = 0.0, H_S = 0.0, H_C = 0.0, H_traj = 0.0;
  std::array<double, 6> q{};     ///< measured gripper arm joints (rad)
  std::array<double, 6> qcmd{};  ///< commanded gripper arm joints (rad)
  std::array<double, 6> qc{};    ///< measured camera arm joints (rad)
  std::array<double, 4> y{};     ///< device positions of the 4 used DOFs
  std::array<double, 4> tau{};   ///< device forces/torques (N, Nm)
  std::array<double, 3> psi{};
  std::array<double, 3> psibar{};
  double tank = 0.0;                           ///< PSPM reservoir (J)
  std::array<double, 7> grip{};                ///< commanded gripper pose in the object frame: x y z (m) qw qx qy qz
  std::uint16_t fault = 0;                     ///< FaultCode of the most severe active fault
  double vision_age_ms = 0.0;
  std::uint64_t deadline_misses = 0;           ///< ticks that started after their period (since start)
  std::uint64_t missed_periods = 0;            ///< periods no tick ran in (skipped slots, stalls; since start)
  // The camera arm's view (Sect. III-E), normalised image coordinates (X/Z, Y/Z):
  std::array<double, 2> img_g{};               ///< the gripper origin
  std::array<double, 2> img_o{};               ///< the object origin
  std::array<double, 3> img_features{};        ///< the servo's features: mid-point x, y and spread
  // The cue's source (issue #17 §2): λ_A = Q†_W Π before K_τ, and the part of it that Π's
  // rotations contribute (the rest is the translations').
  std::array<double, 3> lambda_A{};
  std::array<double, 3> lambda_A_ang{};
};

/// The CSV header line (without newline), columns in the record's order.
std::string_view telemetryCsvHeader() noexcept;

/// Formats one record as a CSV line with '\n' into buf (no allocation, deterministic:
/// 17 significant digits for doubles). Returns the length, or 0 if buf is too small.
std::size_t formatTelemetryCsv(const TelemetryRecord& r, char* buf, std::size_t size) noexcept;

inline constexpr std::size_t kTelemetryCsvLineMax = 2048;

}  // namespace isc
