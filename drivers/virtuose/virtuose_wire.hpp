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

/// PC → device, 1 kHz.
struct [[gnu::packed]] CommandPayload {
  double force[4];      ///< N, N, N, Nm
  std::uint32_t flags;  ///< bit 0: forces enabled (0: the device applies zero force)
  std::uint32_t reserved;
};
static_assert(sizeof(CommandPayload) == 40);
inline constexpr std::uint32_t kFlagForcesEnabled = 1u << 0;

inline constexpr datagram::FrameSpec kStateFrame{kMagic, kState, sizeof(StatePayload)};
inline constexpr datagram::FrameSpec kCommandFrame{kMagic, kCommand, sizeof(CommandPayload)};

void encodeState(const StatePayload& s, std::uint8_t* out) noexcept;
/// False for non-finite values, unknown button bits or an unknown status.
bool decodeState(const std::uint8_t* in, StatePayload& s) noexcept;
void encodeCommand(const CommandPayload& c, std::uint8_t* out) noexcept;
/// False for non-finite forces or unknown flags.
bool decodeCommand(const std::uint8_t* in, CommandPayload& c) noexcept;

}  // namespace isc::drivers::virtuose::wire
