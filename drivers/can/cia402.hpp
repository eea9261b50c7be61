#pragma once
// CANopen / CiA 402 pieces used by the bus and by the simulated nodes: COB-IDs of the
// predefined connection set, NMT, the drive state machine (statusword decoding,
// controlword commands) and the fixed PDO mapping of docs/protocols.md.
#include <cstdint>

#include "drivers/can/can_frame.hpp"

namespace isc::drivers::cia402 {

inline constexpr std::uint32_t kNmtId = 0x000;
inline constexpr std::uint32_t kSyncId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;       // + node id
inline constexpr std::uint32_t kTpdo1Base = 0x180;      // + node id
inline constexpr std::uint32_t kRpdo1Base = 0x200;      // + node id
inline constexpr std::uint32_t kHeartbeatBase = 0x700;  // + node id
inline constexpr std::uint32_t kSdoTxBase = 0x580;      // + node id: server (drive) -> client (host)
inline constexpr std::uint32_t kSdoRxBase = 0x600;      // + node id: client (host) -> server (drive)

/// CiA 301 object 0x1016 sub 1, consumer heartbeat time: bits 16-23 the producer's node
/// id, bits 0-15 the time (ms; 0 = off). On a missed heartbeat the drive takes its
/// communication-error reaction (here: quick stop, then switch-on disabled; EMCY 0x8130).
inline constexpr std::uint16_t kConsumerHeartbeatIndex = 0x1016;
inline constexpr std::uint16_t kEmcyHeartbeatError = 0x8130;

enum NmtCommand : std::uint8_t {
  kNmtStart = 0x01,
  kNmtStop = 0x02,
  kNmtEnterPreOperational = 0x80,
  kNmtResetNode = 0x81
};
enum NmtState : std::uint8_t {
  kNmtBootUp = 0x00,
  kNmtStopped = 0x04,
  kNmtOperational = 0x05,
  kNmtPreOperational = 0x7F
};

/// The CiA 402 power drive state machine.
enum class State : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

State decodeStatusword(std::uint16_t statusword) noexcept;
/// The statusword a drive reports in each state (bits 0-3, 5, 6; voltage enabled bit 4 set).
std::uint16_t statuswordOf(State state) noexcept;

/// Controlword commands (CiA 402 table 48); bit 7 rising edge = fault reset.
namespace controlword {
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kQuickStop = 0x0002;
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOn = 0x0007;  // also "disable operation"
inline constexpr std::uint16_t kEnableOperation = 0x000F;
inline constexpr std::uint16_t kFaultReset = 0x0080;
}  // namespace controlword

/// RPDO1 (host → drive, 0x200 + id, 6 bytes): controlword, target position (counts).
struct [[gnu::packed]] Rpdo1 {
  std::uint16_t controlword;
  std::int32_t targetPosition;
};
static_assert(sizeof(Rpdo1) == 6);

/// TPDO1 (drive → host, 0x180 + id, 6 bytes, sent on each SYNC): statusword, position actual (counts).
struct [[gnu::packed]] Tpdo1 {
  std::uint16_t statusword;
  std::int32_t actualPosition;
};
static_assert(sizeof(Tpdo1) == 6);

/// EMCY (0x080 + id, 8 bytes): error code, error register, 5 manufacturer bytes.
struct Emcy {
  std::uint16_t errorCode = 0;
  std::uint8_t errorRegister = 0;
};

CanFrame makeNmt(NmtCommand command, std::uint8_t nodeId) noexcept;
CanFrame makeSync() noexcept;
CanFrame makeRpdo1(std::uint8_t nodeId, const Rpdo1& pdo) noexcept;
CanFrame makeTpdo1(std::uint8_t nodeId, const Tpdo1& pdo) noexcept;
CanFrame makeEmcy(std::uint8_t nodeId, const Emcy& emcy) noexcept;
CanFrame makeHeartbeat(std::uint8_t nodeId, NmtState state) noexcept;

/// SDO expedited download (host -> drive, 0x600 + id, 8 bytes): a 4-byte value into index:sub.
CanFrame makeSdoDownload(std::uint8_t nodeId, std::uint16_t index, std::uint8_t sub, std::uint32_t value) noexcept;
struct SdoDownload {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t value = 0;
};
/// False unless an expedited download of 1, 2 or 4 bytes with the size indicated.
bool decodeSdoDownload(const CanFrame& frame, SdoDownload& sdo) noexcept;
/// The drive's answer (0x580 + id): download confirmed (0x60) or aborted (0x80, abort code).
CanFrame makeSdoResponse(std::uint8_t nodeId, std::uint16_t index, std::uint8_t sub, bool ok,
                         std::uint32_t abortCode = 0) noexcept;
/// 1 confirmed, -1 aborted, 0 not an SDO download response (or the wrong length).
int decodeSdoResponse(const CanFrame& frame, std::uint16_t& index, std::uint8_t& sub) noexcept;

/// Decoders return false when the frame has the wrong length.
bool decodeRpdo1(const CanFrame& frame, Rpdo1& pdo) noexcept;
bool decodeTpdo1(const CanFrame& frame, Tpdo1& pdo) noexcept;
bool decodeEmcy(const CanFrame& frame, Emcy& emcy) noexcept;

}  // namespace isc::drivers::cia402
