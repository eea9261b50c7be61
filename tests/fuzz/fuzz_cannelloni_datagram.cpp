// libFuzzer harness: cannelloni's UDP datagram format (drivers/can/cannelloni_wire.hpp),
// the CAN-over-UDP transport's parser of outside input. The input is the datagram itself.
// Properties checked besides the sanitizers: a decode that succeeds re-encodes to the same
// bytes, every frame's len is at most 8, and a frame converts to ours or is refused by
// its flags (remote request, error frame) only.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/can/cannelloni_wire.hpp"

#define ISC_FUZZ_CHECK(cond)       \
  do {                             \
    if (!(cond)) __builtin_trap(); \
  } while (0)

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace c = isc::drivers::cannelloni;
  static std::array<c::WireFrame, c::kMaxFrames> frames{};
  c::Header h;
  const c::DecodeError e = c::decode(std::span(data, size), h, frames);
  if (e != c::DecodeError::kNone) return 0;
  ISC_FUZZ_CHECK(h.count <= c::kMaxFrames);
  for (std::size_t i = 0; i < h.count; ++i) {
    ISC_FUZZ_CHECK(frames[i].len <= 8);
    isc::drivers::CanFrame f;
    const isc::drivers::CanIo r = c::toCanFrame(frames[i], f);
    const bool flagged = (frames[i].canId & (c::kRtrFlag | c::kErrFlag)) != 0;
    ISC_FUZZ_CHECK(flagged ? r != isc::drivers::CanIo::kOk : r == isc::drivers::CanIo::kOk);
    if (r == isc::drivers::CanIo::kOk) ISC_FUZZ_CHECK(f.dlc == frames[i].len);
  }
  std::array<std::uint8_t, c::kMaxDatagram> out{};
  const std::size_t n = c::encode(h.sequence, std::span(frames.data(), h.count), out);
  ISC_FUZZ_CHECK(n == size);
  for (std::size_t i = 0; i < n; ++i) ISC_FUZZ_CHECK(out[i] == data[i]);
  return 0;
}
