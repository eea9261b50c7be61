#pragma once
// Wire format of the Virtuose UDP link (docs/protocols.md, "Virtuose link").
// Internal to drivers/: nothing outside sees these structs.
#include <cstdint>

#include "drivers/common/datagram.hpp"

namespace isc::drivers::virtuose::wire {

inline constexpr std::uint32_t kMagic = 0x56435349u;  // "ISCV" in little-endian byte order
enum MessageType : std::uint16_t { kState = 1, kCommand = 2 };

inline constexpr std::uint32_t kButtonDeadman = 1u << 0;
inline constexpr std::uint32_t kButtonEstop = 1u << 1;
inline constexpr std::uint32_t kKnownButtons = kButtonDeadman | kButtonEstop;
enum DeviceStatus : std::uint8_t { kDeviceOk = 0, kDeviceFault = 1 };

/// device → PC, 1 kHz.
struct [[gnu::packed]] StatePayload {
  double position[4];  ///< y: m, m, m, rad
  double velocity[4];  ///< m/s, m/s, m/s, rad/s
  std::uint32_t buttons;
  std::uint8_t deviceStatus;
  std::uint8_t reserved[3];
};
static_assert(sizeof(StatePayload) == 72);

/// What the device end does with a command (docs/haptics.md, "What runs where").
enum CommandMode : std::uint8_t {
  kModeForce = 0,     ///< apply `force` as sent (the coupling computed in the firmware)
  kModeCoupling = 1,  ///< render eq. (17) with PSPM on the device's own samples, towards `setPoint`
};

/// PC → device, 1 kHz. Command format 2 (format 1 was the 40-byte force-only payload, refused
/// by its size): the force mode is format 1's fields; the coupling mode adds the set-point and
/// the whole law, in every datagram, so any one datagram that arrives is enough to render it
/// and no state has to survive a loss (docs/haptics.md, "The wire").
struct [[gnu::packed]] CommandPayload {
  double force[4];        ///< N, N, N, Nm (force mode; 0 in coupling mode)
  std::uint32_t flags;    ///< bit 0: forces enabled (0: the device applies zero force)
  std::uint8_t mode;      ///< CommandMode
  std::uint8_t reserved[3];  ///< 0
  // Coupling mode only (all 0 in force mode):
  double setPoint[4];     ///< ψ = K_M⁻¹ f (m, m, m, rad)
  double stiffness[4];    ///< K_M, diagonal (N/m ×3, N·m/rad)
  double damping[4];      ///< B_M, diagonal (N·s/m ×3, N·m·s/rad)
  double maxForce[4];     ///< τ_max: the coupling's clamp (N ×3, N·m)
  double maxEnergy;       ///< E_max: the reservoir's cap (J)
  double initialEnergy;   ///< E(0): the reservoir the device starts with (J), ≤ maxEnergy
};
static_assert(sizeof(CommandPayload) == 184);
inline constexpr std::uint32_t kFlagForcesEnabled = 1u << 0;

/// The ranges a coupling-mode command is checked against: the firmware's declared ranges of
/// the same parameters ([haptics] stiffness, damping, max_force; [pspm] max_energy_j,
/// initial_energy_j; tests/drivers/virtuose/virtuose_coupling_test.cpp holds them equal), and
/// a set-point bound far outside any handle's reach (a larger one is a corrupt datagram).
inline constexpr double kMinStiffness = 1e-6, kMaxStiffness = 1e5;
inline constexpr double kMinDamping = 1e-6, kMaxDamping = 1e3;
inline constexpr double kMinMaxForce = 1e-3, kMaxMaxForce = 100.0;
inline constexpr double kMaxMaxEnergy = 100.0;
inline constexpr double kMaxSetPoint = 10.0;  ///< |ψ_i| (m, rad)

/// Why a command payload was refused (counted per reason at the device end).
enum class CommandReject : std::uint8_t {
  kNone = 0,
  kNonFiniteForce,
  kUnknownFlags,
  kUnknownMode,
  kReservedNotZero,
  kCouplingFieldsInForceMode,  ///< force mode with any coupling field non-zero
  kSetPoint,                   ///< non-finite or beyond kMaxSetPoint
  kStiffness,
  kDamping,
  kMaxForce,
  kMaxEnergy,
  kInitialEnergy,              ///< non-finite, negative or above maxEnergy
  kCount
};
const char* toString(CommandReject r) noexcept;

inline constexpr datagram::FrameSpec kStateFrame{kMagic, kState, sizeof(StatePayload)};
inline constexpr datagram::FrameSpec kCommandFrame{kMagic, kCommand, sizeof(CommandPayload)};

void encodeState(const StatePayload& s, std::uint8_t* out) noexcept;
/// False for non-finite values, unknown button bits or an unknown status.
bool decodeState(const std::uint8_t* in, StatePayload& s) noexcept;
void encodeCommand(const CommandPayload& c, std::uint8_t* out) noexcept;
/// Decodes every field and checks them (checkCommand); false unless none.
bool decodeCommand(const std::uint8_t* in, CommandPayload& c) noexcept;
/// The first reason the decoded command is refused, in the order of the enum; none if valid.
CommandReject checkCommand(const CommandPayload& c) noexcept;
/// decodeCommand's verdict as a reason (DatagramLink's per-reason counter).
std::uint8_t classifyCommand(const std::uint8_t* in) noexcept;

}  // namespace isc::drivers::virtuose::wire
