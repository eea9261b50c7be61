#include "drivers/common/datagram.hpp"

#include <sodium.h>

#include <cstring>

#include "drivers/common/crc32.hpp"
#include "drivers/common/little_endian.hpp"

namespace isc::drivers::datagram {
namespace {

void mac(const Key& key, const std::uint8_t* data, std::size_t size, std::uint8_t* out) noexcept {
  crypto_generichash(out, kMacSize, data, size, key.data(), key.size());
}

}  // namespace

void encodeFrame(const FrameSpec& spec, const Header& h, const std::uint8_t* payload, std::uint8_t* out,
                 const Key* key) noexcept {
  le::Writer w(out);
  w.u32(spec.magic);
  w.u16(kVersion);
  w.u16(spec.type);
  w.u64(h.sequence);
  w.u64(h.timestampNs);
  w.u64(h.echoTimestampNs);
  w.u32(h.echoHoldNs);
  w.u32(h.session);
  w.u16(spec.payloadSize);
  w.u16(key != nullptr ? kFlagAuthenticated : 0);
  w.u32(0);
  std::memcpy(out + kHeaderSize, payload, spec.payloadSize);
  const std::size_t covered = kHeaderSize + spec.payloadSize;
  if (key != nullptr) {
    mac(*key, out, covered, out + covered);
  } else {
    le::Writer t(out + covered);
    t.u32(crc32(out, covered));
  }
}

FrameError decodeFrame(const FrameSpec& spec, const std::uint8_t* data, std::size_t size, Header& header,
                       const Key* key) noexcept {
  if (size != spec.datagramSize(key != nullptr)) return FrameError::kBadSize;
  le::Reader r(data);
  header.magic = r.u32();
  if (header.magic != spec.magic) return FrameError::kBadMagic;
  const std::size_t covered = kHeaderSize + spec.payloadSize;
  if (key != nullptr) {
    std::uint8_t expected[kMacSize];
    mac(*key, data, covered, expected);
    if (sodium_memcmp(expected, data + covered, kMacSize) != 0) return FrameError::kBadAuth;
  } else {
    le::Reader t(data + covered);
    if (t.u32() != crc32(data, covered)) return FrameError::kBadChecksum;
  }
  header.version = r.u16();
  if (header.version != kVersion) return FrameError::kBadVersion;
  header.type = r.u16();
  header.sequence = r.u64();
  header.timestampNs = r.u64();
  header.echoTimestampNs = r.u64();
  header.echoHoldNs = r.u32();
  header.session = r.u32();
  header.payloadSize = r.u16();
  header.flags = r.u16();
  if (header.type != spec.type || header.payloadSize != spec.payloadSize) return FrameError::kBadType;
  if (((header.flags & kFlagAuthenticated) != 0) != (key != nullptr)) return FrameError::kBadAuth;
  return FrameError::kNone;
}

}  // namespace isc::drivers::datagram
