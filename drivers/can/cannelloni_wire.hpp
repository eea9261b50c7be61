#pragma once
// The UDP datagram format of cannelloni (a SocketCAN-over-Ethernet tunnel used with real
// CAN/Ethernet gateways; its doc/udp_format.md, "format version 2"), implemented from the
// spec: a 5-byte header, then `count` CAN frames back to back. Big-endian throughout.
//
//   header: version u8 (2), op code u8 (0 = DATA), sequence u8 (wraps), count u16
//   frame:  can_id u32 (Linux can_id: bit 31 EFF, bit 30 RTR, bit 29 ERR, 11/29-bit id),
//           len u8 (0..8; bit 7 set = a CAN FD frame, followed by a flags byte), data[len]
//
// Pure functions on caller-owned buffers (fuzzed: tests/fuzz/fuzz_cannelloni_datagram.cpp):
// no allocation, no exception, every length checked before it is read.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/can/can_frame.hpp"
#include "drivers/can/can_transport.hpp"

namespace isc::drivers::cannelloni {

inline constexpr std::uint8_t kVersion = 2;
inline constexpr std::uint8_t kOpData = 0;  ///< cannelloni's op codes: DATA 0, ACK 1, NACK 2
inline constexpr std::size_t kHeaderSize = 5;
inline constexpr std::size_t kFrameHeaderSize = 5;  ///< can_id + len (classic CAN)
inline constexpr std::uint8_t kCanFdFlag = 0x80;    ///< in len
inline constexpr std::uint32_t kEffFlag = 0x80000000u;
inline constexpr std::uint32_t kRtrFlag = 0x40000000u;
inline constexpr std::uint32_t kErrFlag = 0x20000000u;
inline constexpr std::uint32_t kSffMask = 0x000007FFu;
inline constexpr std::uint32_t kEffMask = 0x1FFFFFFFu;
inline constexpr std::uint32_t kErrBusOff = 0x00000040u;  ///< <linux/can/error.h> CAN_ERR_BUSOFF
/// The largest datagram we read or write (one Ethernet MTU's UDP payload holds more; a
/// CiA 402 bus never needs it). Larger datagrams are refused whole.
inline constexpr std::size_t kMaxDatagram = 512;
inline constexpr std::size_t kMaxFrames = (kMaxDatagram - kHeaderSize) / kFrameHeaderSize;

/// One frame as on the wire: the raw Linux can_id with its flags, the length, the data.
struct WireFrame {
  std::uint32_t canId = 0;
  std::uint8_t len = 0;  ///< 0..8
  std::array<std::uint8_t, 8> data{};
};

enum class DecodeError : std::uint8_t {
  kNone,
  kTooShort,       ///< shorter than the header
  kTooLong,        ///< longer than kMaxDatagram
  kBadVersion,     ///< not format version 2
  kBadOpCode,      ///< not DATA (ACK/NACK belong to cannelloni's SCTP mode)
  kTooManyFrames,  ///< count beyond kMaxFrames
  kCanFd,          ///< a CAN FD frame (len bit 7): this bus is classic CAN
  kBadLength,      ///< a classic frame's len beyond 8
  kTruncated,      ///< fewer bytes than count frames need
  kTrailingBytes,  ///< bytes left after count frames
};
const char* toString(DecodeError e) noexcept;

struct Header {
  std::uint8_t version = kVersion;
  std::uint8_t opCode = kOpData;
  std::uint8_t sequence = 0;
  std::uint16_t count = 0;
};

/// Decodes a whole datagram into `frames` (which must hold kMaxFrames); on anything but
/// DecodeError::kNone nothing of it may be used. `count` is header.count on success.
DecodeError decode(std::span<const std::uint8_t> datagram, Header& header, std::span<WireFrame> frames) noexcept;
/// Encodes a DATA datagram; returns its size, or 0 when `out` is too small or a frame's
/// len is beyond 8 (nothing usable written).
std::size_t encode(std::uint8_t sequence, std::span<const WireFrame> frames, std::span<std::uint8_t> out) noexcept;

/// A wire frame into ours, with fromKernelFrame's rules (drivers/can/socketcan_transport):
/// ok (a data frame), busOff (an error frame reporting bus-off), ignored (another error
/// frame, a remote request).
CanIo toCanFrame(const WireFrame& wire, CanFrame& out) noexcept;
/// Ours onto the wire (EFF flag for an extended id; dlc beyond 8 is cut to 8).
WireFrame fromCanFrame(const CanFrame& frame) noexcept;

}  // namespace isc::drivers::cannelloni
