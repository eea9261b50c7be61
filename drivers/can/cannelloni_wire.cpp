#include "drivers/can/cannelloni_wire.hpp"

#include <algorithm>

namespace isc::drivers::cannelloni {
namespace {

std::uint32_t be32(const std::uint8_t* p) noexcept {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}

void putBe32(std::uint8_t* p, std::uint32_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}

}  // namespace

const char* toString(DecodeError e) noexcept {
  switch (e) {
    case DecodeError::kNone: return "none";
    case DecodeError::kTooShort: return "too short";
    case DecodeError::kTooLong: return "too long";
    case DecodeError::kBadVersion: return "bad version";
    case DecodeError::kBadOpCode: return "bad op code";
    case DecodeError::kTooManyFrames: return "too many frames";
    case DecodeError::kCanFd: return "CAN FD frame";
    case DecodeError::kBadLength: return "bad frame length";
    case DecodeError::kTruncated: return "truncated";
    case DecodeError::kTrailingBytes: return "trailing bytes";
  }
  return "?";
}

DecodeError decode(std::span<const std::uint8_t> d, Header& h, std::span<WireFrame> frames) noexcept {
  if (d.size() < kHeaderSize) return DecodeError::kTooShort;
  if (d.size() > kMaxDatagram) return DecodeError::kTooLong;
  Header in;
  in.version = d[0];
  in.opCode = d[1];
  in.sequence = d[2];
  in.count = static_cast<std::uint16_t>((d[3] << 8) | d[4]);
  if (in.version != kVersion) return DecodeError::kBadVersion;
  if (in.opCode != kOpData) return DecodeError::kBadOpCode;
  if (in.count > kMaxFrames || in.count > frames.size()) return DecodeError::kTooManyFrames;
  std::size_t at = kHeaderSize;
  for (std::size_t i = 0; i < in.count; ++i) {
    if (d.size() - at < kFrameHeaderSize) return DecodeError::kTruncated;
    WireFrame& f = frames[i];
    f.canId = be32(&d[at]);
    const std::uint8_t len = d[at + 4];
    at += kFrameHeaderSize;
    if ((len & kCanFdFlag) != 0) return DecodeError::kCanFd;
    if (len > 8) return DecodeError::kBadLength;
    if (d.size() - at < len) return DecodeError::kTruncated;
    f.len = len;
    f.data.fill(0);
    std::copy_n(&d[at], len, f.data.begin());
    at += len;
  }
  if (at != d.size()) return DecodeError::kTrailingBytes;
  h = in;
  return DecodeError::kNone;
}

std::size_t encode(std::uint8_t sequence, std::span<const WireFrame> frames, std::span<std::uint8_t> out) noexcept {
  if (frames.size() > kMaxFrames) return 0;
  std::size_t need = kHeaderSize;
  for (const WireFrame& f : frames) {
    if (f.len > 8) return 0;
    need += kFrameHeaderSize + f.len;
  }
  if (need > out.size() || need > kMaxDatagram) return 0;
  out[0] = kVersion;
  out[1] = kOpData;
  out[2] = sequence;
  out[3] = static_cast<std::uint8_t>(frames.size() >> 8);
  out[4] = static_cast<std::uint8_t>(frames.size());
  std::size_t at = kHeaderSize;
  for (const WireFrame& f : frames) {
    putBe32(&out[at], f.canId);
    out[at + 4] = f.len;
    at += kFrameHeaderSize;
    std::copy_n(f.data.begin(), f.len, &out[at]);
    at += f.len;
  }
  return at;
}

CanIo toCanFrame(const WireFrame& w, CanFrame& out) noexcept {
  if ((w.canId & kErrFlag) != 0) return (w.canId & kErrBusOff) != 0 ? CanIo::kBusOff : CanIo::kIgnored;
  if ((w.canId & kRtrFlag) != 0) return CanIo::kIgnored;
  CanFrame f;
  f.extended = (w.canId & kEffFlag) != 0;
  f.id = f.extended ? (w.canId & kEffMask) : (w.canId & kSffMask);
  f.dlc = w.len > 8 ? 8 : w.len;
  f.data.fill(0);
  std::copy_n(w.data.begin(), f.dlc, f.data.begin());
  out = f;
  return CanIo::kOk;
}

WireFrame fromCanFrame(const CanFrame& frame) noexcept {
  WireFrame w;
  w.canId = frame.extended ? ((frame.id & kEffMask) | kEffFlag) : (frame.id & kSffMask);
  w.len = frame.dlc > 8 ? 8 : frame.dlc;
  std::copy_n(frame.data.begin(), w.len, w.data.begin());
  return w;
}

}  // namespace isc::drivers::cannelloni
