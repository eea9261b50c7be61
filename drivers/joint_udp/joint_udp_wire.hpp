#pragma once
// Wire format of the joint-drive UDP link (docs/protocols.md, "Joint UDP link").
#include <cstdint>

#include "drivers/common/datagram.hpp"

namespace isc::drivers::joint_udp::wire {

inline constexpr std::uint32_t kMagic = 0x4A435349u;  // "ISCJ"
enum MessageType : std::uint16_t { kState = 1, kCommand = 2 };

/// Per-drive status byte, same order as hal::DriveStatus minus linkLost (host-side).
enum DriveStatusByte : std::uint8_t { kDisabled = 0, kEnabled = 1, kFault = 2, kQuickStop = 3 };
/// Requested mode, sticky: repeated in every command so a lost datagram loses nothing.
enum Mode : std::uint8_t { kModeDisable = 0, kModeEnable = 1, kModeQuickStop = 2 };

/// drives → PC.
struct [[gnu::packed]] StatePayload {
  double position[6];  ///< rad
  double velocity[6];  ///< rad/s
  std::uint8_t status[6];
  std::uint8_t reserved[2];
};
static_assert(sizeof(StatePayload) == 104);

/// PC → drives.
struct [[gnu::packed]] CommandPayload {
  double target[6];              ///< rad
  std::uint8_t mode;             ///< Mode
  std::uint8_t faultResetCount;  ///< incremented by each faultReset(): the drives reset on a change
  std::uint8_t reserved[6];
};
static_assert(sizeof(CommandPayload) == 56);

inline constexpr datagram::FrameSpec kStateFrame{kMagic, kState, sizeof(StatePayload)};
inline constexpr datagram::FrameSpec kCommandFrame{kMagic, kCommand, sizeof(CommandPayload)};

void encodeState(const StatePayload& s, std::uint8_t* out) noexcept;
bool decodeState(const std::uint8_t* in, StatePayload& s) noexcept;
void encodeCommand(const CommandPayload& c, std::uint8_t* out) noexcept;
bool decodeCommand(const std::uint8_t* in, CommandPayload& c) noexcept;

}  // namespace isc::drivers::joint_udp::wire
