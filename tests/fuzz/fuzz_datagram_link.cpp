// libFuzzer harness: DatagramLink's per-datagram logic (drivers/common/datagram_link.hpp,
// link_acceptor.hpp) — peer check, framing, payload values, the session and sequence rules
// and the round trip — on a stream of datagrams an attacker or a broken peer could send.
//
// Input: a sequence of records [flags 1 B][dt 2 B][length 2 B][bytes]:
//   flags bit 0: from the configured peer; bit 1: "repair" — make the bytes a well-formed
//   Virtuose state datagram (header with the record's session and sequence, valid CRC) so the
//   acceptor is reached; bit 2: the session is 1 (the first session seen), else from the bytes.
//   dt: microseconds the clock advances before the datagram (so silences and resyncs happen).
// Properties (trap on violation): nothing from another address is ever taken; a datagram is
// taken only with a verdict that allows it; within one session and without a silence, taken
// sequences strictly increase by at most maxSequenceJump; the round trip is finite or
// unknown; every received datagram lands in exactly one counter.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "drivers/common/crc32.hpp"
#include "drivers/common/datagram_link.hpp"
#include "drivers/common/little_endian.hpp"
#include "drivers/virtuose/virtuose_wire.hpp"
#include "drivers/sim/simulated_clock.hpp"

namespace {
namespace dg = isc::drivers::datagram;
namespace w = isc::drivers::virtuose::wire;

#define ISC_FUZZ_CHECK(cond) \
  do {                       \
    if (!(cond)) __builtin_trap(); \
  } while (0)

std::uint64_t read64(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8 && i < n; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  isc::sim::SimulatedClock clock(1.0);
  isc::drivers::UdpLinkConfig config;
  config.peerPort = 9;  // never sent to: the harness only offers
  config.linkTimeout = 0.05;
  config.maxSequenceJump = 1000;
  isc::drivers::DatagramLink<w::StatePayload> link(config, clock, w::kStateFrame, w::kCommandFrame, &w::decodeState);

  std::uint32_t lastSession = 0;
  std::uint64_t lastSequence = 0;
  double lastAccept = -1.0;
  bool any = false;
  std::size_t at = 0;
  while (at + 5 <= size) {
    const std::uint8_t flags = data[at];
    const double dt = static_cast<double>(data[at + 1] | (data[at + 2] << 8)) * 1e-6;
    std::size_t length = static_cast<std::size_t>(data[at + 3] | (data[at + 4] << 8));
    at += 5;
    length = std::min(length, size - at);
    std::vector<std::uint8_t> bytes(data + at, data + at + length);
    bytes.reserve(1);  // a valid pointer even for an empty datagram
    at += length;
    clock.advance(dt);
    if (flags & 2u) {
      // A well-formed state datagram: the record's bytes supply the payload, session and sequence.
      std::vector<std::uint8_t> frame(w::kStateFrame.datagramSize(), 0);
      std::vector<std::uint8_t> payload(w::kStateFrame.payloadSize, 0);
      if (!bytes.empty()) std::memcpy(payload.data(), bytes.data(), std::min(bytes.size(), payload.size()));
      dg::Header h;
      h.sequence = read64(bytes.data() + std::min<std::size_t>(bytes.size(), 72), bytes.size() > 72 ? bytes.size() - 72 : 0);
      h.session = (flags & 4u) ? 1u : static_cast<std::uint32_t>(read64(bytes.data() + std::min<std::size_t>(bytes.size(), 80),
                                                                       bytes.size() > 80 ? bytes.size() - 80 : 0));
      h.timestampNs = 1;
      h.echoTimestampNs = read64(bytes.data(), bytes.size());
      dg::encodeFrame(w::kStateFrame, h, payload.data(), frame.data());
      bytes = frame;
    }
    const isc::drivers::LinkCounters before = link.counters();
    const bool fromPeer = (flags & 1u) != 0;
    const double now = clock.now();
    dg::Header h;
    const bool wellFormed = dg::decodeFrame(w::kStateFrame, bytes.data(), bytes.size(), h) == dg::FrameError::kNone;
    const bool taken = link.offer(bytes.data(), bytes.size(), fromPeer, now);
    const isc::drivers::LinkCounters& c = link.counters();
    ISC_FUZZ_CHECK(c.received == before.received + 1);
    ISC_FUZZ_CHECK(!taken || fromPeer);
    ISC_FUZZ_CHECK(!taken || wellFormed);
    if (taken) {
      const bool resync = !any || now - lastAccept > config.linkTimeout;
      if (!resync) {
        ISC_FUZZ_CHECK(h.session == lastSession);
        ISC_FUZZ_CHECK(h.sequence > lastSequence && h.sequence - lastSequence <= config.maxSequenceJump);
      }
      ISC_FUZZ_CHECK(link.lastSequence() == h.sequence);
      lastSession = h.session;
      lastSequence = h.sequence;
      lastAccept = now;
      any = true;
    }
    const std::uint64_t drops = (c.wrongPeer - before.wrongPeer) + (c.badSize - before.badSize) +
                                (c.badMagic - before.badMagic) + (c.badChecksum - before.badChecksum) +
                                (c.badVersion - before.badVersion) + (c.badType - before.badType) +
                                (c.badAuth - before.badAuth) + (c.badValue - before.badValue) +
                                (c.stale - before.stale) + (c.tooFarAhead - before.tooFarAhead) +
                                (c.otherSession - before.otherSession);
    ISC_FUZZ_CHECK(drops == (taken ? 0u : 1u));
    ISC_FUZZ_CHECK(link.roundTrip() < 0.0 || std::isfinite(link.roundTrip()));
  }
  return 0;
}
