#pragma once
// Shared driver for the two UDP datagram harnesses (Virtuose, joint drives): the
// framing of drivers/common/datagram.hpp plus one protocol's payload decoders.
//
// Input layout: byte 0 selects what the harness does with the rest (the datagram):
//   bit 0: decode as the command frame instead of the state frame (for the repair path)
//   bit 1: "repair" — pad/truncate to the frame size, write a valid header and CRC so
//          the payload decoders are reached (a random CRC never matches)
// The raw bytes (without byte 0) are always also fed to decodeFrame for both specs.
// Every buffer handed to the code under test is a heap copy of exactly its size so
// AddressSanitizer sees any over-read.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "drivers/common/crc32.hpp"
#include "drivers/common/datagram.hpp"
#include "drivers/common/little_endian.hpp"

namespace isc::fuzz {

namespace dg = isc::drivers::datagram;

#define ISC_FUZZ_CHECK(cond) \
  do {                       \
    if (!(cond)) __builtin_trap(); \
  } while (0)

/// Codec: struct with State/Command payload types and static decode/encode functions.
template <class Codec>
void decodeWithSpec(const dg::FrameSpec& spec, bool isCommand, const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> buf(data, data + size);
  dg::Header h{};
  const dg::FrameError e = dg::decodeFrame(spec, buf.data(), buf.size(), h);
  ISC_FUZZ_CHECK(e <= dg::FrameError::kBadAuth);
  if (e != dg::FrameError::kNone) return;
  ISC_FUZZ_CHECK(size == spec.datagramSize());
  ISC_FUZZ_CHECK(h.magic == spec.magic && h.type == spec.type && h.payloadSize == spec.payloadSize &&
                 h.version == dg::kVersion);
  // The payload decoders read exactly payloadSize bytes from data + kHeaderSize.
  std::vector<std::uint8_t> payload(buf.begin() + dg::kHeaderSize, buf.begin() + dg::kHeaderSize + spec.payloadSize);
  std::vector<std::uint8_t> frame(spec.datagramSize());
  if (isCommand) {
    typename Codec::Command c{};
    if (!Codec::decodeCommand(payload.data(), c)) return;
    std::vector<std::uint8_t> enc(spec.payloadSize);
    Codec::encodeCommand(c, enc.data());
    typename Codec::Command c2{};
    ISC_FUZZ_CHECK(Codec::decodeCommand(enc.data(), c2));
    ISC_FUZZ_CHECK(Codec::sameCommand(c, c2));
    dg::encodeFrame(spec, h, enc.data(), frame.data());
  } else {
    typename Codec::State s{};
    if (!Codec::decodeState(payload.data(), s)) return;
    std::vector<std::uint8_t> enc(spec.payloadSize);
    Codec::encodeState(s, enc.data());
    typename Codec::State s2{};
    ISC_FUZZ_CHECK(Codec::decodeState(enc.data(), s2));
    ISC_FUZZ_CHECK(Codec::sameState(s, s2));
    dg::encodeFrame(spec, h, enc.data(), frame.data());
  }
  // A re-encoded frame always decodes, with the same header.
  dg::Header h2{};
  ISC_FUZZ_CHECK(dg::decodeFrame(spec, frame.data(), frame.size(), h2) == dg::FrameError::kNone);
  ISC_FUZZ_CHECK(h2.sequence == h.sequence && h2.timestampNs == h.timestampNs && h2.session == h.session &&
                 h2.echoTimestampNs == h.echoTimestampNs && h2.echoHoldNs == h.echoHoldNs);
}

template <class Codec>
int fuzzDatagram(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t mode = data[0];
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  if (n > 4 * dg::kMaxDatagramSize) return 0;

  decodeWithSpec<Codec>(Codec::kStateFrame, false, body, n);
  decodeWithSpec<Codec>(Codec::kCommandFrame, true, body, n);

  if ((mode & 2u) != 0) {
    const bool isCommand = (mode & 1u) != 0;
    const dg::FrameSpec spec = isCommand ? Codec::kCommandFrame : Codec::kStateFrame;
    std::vector<std::uint8_t> fixed(spec.datagramSize(), 0);
    std::memcpy(fixed.data(), body, n < fixed.size() ? n : fixed.size());
    // Keep the sequence, timestamps and session from the input; make everything else valid.
    isc::drivers::le::Writer w(fixed.data());
    w.u32(spec.magic);
    w.u16(dg::kVersion);
    w.u16(spec.type);
    isc::drivers::le::Writer p(fixed.data() + 40);
    p.u16(spec.payloadSize);
    p.u16(0);  // flags: plain (CRC) mode
    const std::size_t covered = dg::kHeaderSize + spec.payloadSize;
    isc::drivers::le::Writer t(fixed.data() + covered);
    t.u32(isc::drivers::crc32(fixed.data(), covered));
    decodeWithSpec<Codec>(spec, isCommand, fixed.data(), fixed.size());
  }
  return 0;
}

/// Bitwise equality of doubles (decoders accept only finite values, so == would do too).
inline bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace isc::fuzz
