// What a datagram costs to frame and check, in plain (CRC-32) and authenticated (BLAKE2b MAC)
// mode: the Virtuose state datagram, both directions of the link every tick (docs/safety.md,
// "When to authenticate the UDP links").
#include <benchmark/benchmark.h>

#include <array>

#include "drivers/common/datagram.hpp"
#include "drivers/common/datagram_link.hpp"
#include "drivers/virtuose/virtuose_wire.hpp"

namespace isc::drivers {
namespace {

namespace w = virtuose::wire;

void frameAndCheck(benchmark::State& state, const datagram::Key* key) {
  (void)newSessionId();  // libsodium initialised, as a link's construction does
  std::array<std::uint8_t, sizeof(w::StatePayload)> payload{};
  std::array<std::uint8_t, datagram::kMaxDatagramSize> frame{};
  datagram::Header h;
  h.session = 7;
  const std::size_t size = w::kStateFrame.datagramSize(key != nullptr);
  for (auto _ : state) {
    ++h.sequence;
    datagram::encodeFrame(w::kStateFrame, h, payload.data(), frame.data(), key);
    datagram::Header out;
    benchmark::DoNotOptimize(datagram::decodeFrame(w::kStateFrame, frame.data(), size, out, key));
  }
}

void BM_DatagramCrc(benchmark::State& state) { frameAndCheck(state, nullptr); }
void BM_DatagramMac(benchmark::State& state) {
  datagram::Key key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(i * 7 + 3);
  frameAndCheck(state, &key);
}
BENCHMARK(BM_DatagramCrc)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_DatagramMac)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace isc::drivers
