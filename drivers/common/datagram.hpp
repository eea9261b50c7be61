#pragma once
// The datagram framing shared by the UDP links (Virtuose and joint drives), see
// docs/protocols.md: [header 48 B][payload][trailer], all little-endian. The trailer is a
// CRC-32 (4 B) in plain mode, or a 16-byte keyed MAC (BLAKE2b, libsodium) over header
// and payload in authenticated mode (docs/safety.md, "When to authenticate").
#include <array>
#include <cstddef>
#include <cstdint>

namespace isc::drivers::datagram {

inline constexpr std::uint16_t kVersion = 2;  ///< 2: session, echo of the peer's time, MAC mode

/// Wire layout of the header (documentation and size check; encoded field by field).
struct [[gnu::packed]] WireHeader {
  std::uint32_t magic;            ///< protocol tag ('ISCV' Virtuose, 'ISCJ' joints)
  std::uint16_t version;          ///< kVersion
  std::uint16_t type;             ///< message type of the protocol
  std::uint64_t sequence;         ///< per sender session, strictly increasing from 1
  std::uint64_t timestampNs;      ///< sender's monotonic clock at sending (ns)
  std::uint64_t echoTimestampNs;  ///< timestampNs of the newest datagram the sender accepted from its peer (0: none)
  std::uint32_t echoHoldNs;       ///< how long the sender held that datagram before this send (ns, saturated)
  std::uint32_t session;          ///< random, non-zero, new at every start of the sender: a restart is a new session
  std::uint16_t payloadSize;      ///< bytes of payload that follow
  std::uint16_t flags;            ///< bit 0: authenticated (MAC trailer)
  std::uint32_t reserved;         ///< 0
};
static_assert(sizeof(WireHeader) == 48);
inline constexpr std::size_t kHeaderSize = sizeof(WireHeader);
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kMacSize = 16;
inline constexpr std::size_t kMaxDatagramSize = 512;
inline constexpr std::uint16_t kFlagAuthenticated = 1u << 0;

/// A 32-byte secret shared by both ends of an authenticated link.
using Key = std::array<std::uint8_t, 32>;

struct FrameSpec {
  std::uint32_t magic = 0;
  std::uint16_t type = 0;
  std::uint16_t payloadSize = 0;
  /// Bytes on the wire in plain (CRC) or authenticated (MAC) mode.
  constexpr std::size_t datagramSize(bool authenticated = false) const noexcept {
    return kHeaderSize + payloadSize + (authenticated ? kMacSize : kCrcSize);
  }
};

struct Header {
  std::uint32_t magic = 0;
  std::uint16_t version = 0;
  std::uint16_t type = 0;
  std::uint64_t sequence = 0;
  std::uint64_t timestampNs = 0;
  std::uint64_t echoTimestampNs = 0;
  std::uint32_t echoHoldNs = 0;
  std::uint32_t session = 0;
  std::uint16_t payloadSize = 0;
  std::uint16_t flags = 0;
};

enum class FrameError : std::uint8_t { kNone, kBadSize, kBadMagic, kBadChecksum, kBadVersion, kBadType, kBadAuth };

/// Writes header (h's sequence, timestamps, session; magic, version, type, size and flags
/// from spec and key), payload (copied) and trailer into out (spec.datagramSize(key) bytes).
/// key null: CRC-32 trailer; otherwise the MAC under *key.
void encodeFrame(const FrameSpec& spec, const Header& h, const std::uint8_t* payload, std::uint8_t* out,
                 const Key* key = nullptr) noexcept;

/// Checks a received datagram of `size` bytes against spec, in the order size, magic,
/// trailer (CRC, or MAC under *key: a datagram in the other mode is badAuth), version,
/// type (and payloadSize field). On none, header is filled and the payload starts at
/// data + kHeaderSize.
FrameError decodeFrame(const FrameSpec& spec, const std::uint8_t* data, std::size_t size, Header& header,
                       const Key* key = nullptr) noexcept;

}  // namespace isc::drivers::datagram
