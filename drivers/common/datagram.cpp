#include "drivers/common/datagram.hpp"

#include <cstring>

#include "drivers/common/crc32.hpp"
#include "drivers/common/little_endian.hpp"

namespace isc::drivers::datagram {

void encodeFrame(const FrameSpec& spec, std::uint64_t sequence, std::uint64_t timestampNs, const std::uint8_t* payload,
                 std::uint8_t* out) noexcept {
  le::Writer w(out);
  w.u32(spec.magic);
  w.u16(kVersion);
  w.u16(spec.type);
  w.u64(sequence);
  w.u64(timestampNs);
  w.u16(spec.payloadSize);
  w.u16(0);
  w.u32(0);
  std::memcpy(out + kHeaderSize, payload, spec.payloadSize);
  const std::size_t covered = kHeaderSize + spec.payloadSize;
  le::Writer t(out + covered);
  t.u32(crc32(out, covered));
}

FrameError decodeFrame(const FrameSpec& spec, const std::uint8_t* data, std::size_t size, Header& header) noexcept {
  if (size != spec.datagramSize()) return FrameError::badSize;
  le::Reader r(data);
  header.magic = r.u32();
  if (header.magic != spec.magic) return FrameError::badMagic;
  const std::size_t covered = kHeaderSize + spec.payloadSize;
  le::Reader t(data + covered);
  if (t.u32() != crc32(data, covered)) return FrameError::badChecksum;
  header.version = r.u16();
  if (header.version != kVersion) return FrameError::badVersion;
  header.type = r.u16();
  header.sequence = r.u64();
  header.timestampNs = r.u64();
  header.payloadSize = r.u16();
  if (header.type != spec.type || header.payloadSize != spec.payloadSize) return FrameError::badType;
  return FrameError::none;
}

}  // namespace isc::drivers::datagram
