#pragma once
// The datagram framing shared by the UDP links (Virtuose and joint drives), see
// docs/protocols.md: [header 32 B][payload][CRC-32 of header+payload, 4 B], all
// little-endian.
#include <cstddef>
#include <cstdint>

namespace isc::drivers::datagram {

inline constexpr std::uint16_t kVersion = 1;

/// Wire layout of the header (documentation and size check; encoded field by field).
struct [[gnu::packed]] WireHeader {
  std::uint32_t magic;        ///< protocol tag ('ISCV' Virtuose, 'ISCJ' joints)
  std::uint16_t version;      ///< kVersion
  std::uint16_t type;         ///< message type of the protocol
  std::uint64_t sequence;     ///< per sender, strictly increasing from 1
  std::uint64_t timestampNs;  ///< sender's monotonic clock at sending (ns), informative
  std::uint16_t payloadSize;  ///< bytes of payload that follow
  std::uint16_t reserved0;    ///< 0
  std::uint32_t reserved1;    ///< 0
};
static_assert(sizeof(WireHeader) == 32);
inline constexpr std::size_t kHeaderSize = sizeof(WireHeader);
inline constexpr std::size_t kTrailerSize = 4;
inline constexpr std::size_t kMaxDatagramSize = 512;

struct FrameSpec {
  std::uint32_t magic = 0;
  std::uint16_t type = 0;
  std::uint16_t payloadSize = 0;
  constexpr std::size_t datagramSize() const noexcept { return kHeaderSize + payloadSize + kTrailerSize; }
};

struct Header {
  std::uint32_t magic = 0;
  std::uint16_t version = 0;
  std::uint16_t type = 0;
  std::uint64_t sequence = 0;
  std::uint64_t timestampNs = 0;
  std::uint16_t payloadSize = 0;
};

enum class FrameError : std::uint8_t { none, badSize, badMagic, badChecksum, badVersion, badType };

/// Writes header, payload (copied) and CRC into out (spec.datagramSize() bytes).
void encodeFrame(const FrameSpec& spec, std::uint64_t sequence, std::uint64_t timestampNs, const std::uint8_t* payload,
                 std::uint8_t* out) noexcept;

/// Checks a received datagram of `size` bytes against spec, in the order size, magic,
/// checksum, version, type (and payloadSize field). On none, header is filled and the
/// payload starts at data + kHeaderSize.
FrameError decodeFrame(const FrameSpec& spec, const std::uint8_t* data, std::size_t size, Header& header) noexcept;

}  // namespace isc::drivers::datagram
