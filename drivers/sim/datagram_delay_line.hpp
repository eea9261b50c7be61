#pragma once
// A simulated network in front of one direction of a UDP link, at the device end (isc-cell's
// haptic_delay and haptic_loss, docs/bench.md): each datagram that enters is dropped with the
// loss probability or held until its arrival time, now + delay + a uniform [0, jitter] draw;
// datagrams leave in order of arrival time, so a jittered one can be overtaken (the receiver
// then drops the older one as stale, as it would on a real network). The same rule as the
// in-process cell's link (SimCell): a datagram keeps the condition it was sent under.
// Fixed capacity (no allocation after construction), seeded draws (a run repeats its losses).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <random>

#include "drivers/common/datagram.hpp"

namespace isc::sim {

/// The condition of one direction of the wire (s, s, fraction in [0, 1]).
struct WireCondition {
  double delay = 0.0;
  double jitter = 0.0;
  double loss = 0.0;
  bool active() const noexcept { return delay > 0.0 || jitter > 0.0 || loss > 0.0; }
};

class DatagramDelayLine {
 public:
  /// Datagrams in flight at most: 250 ms of delay + 50 ms of jitter at 1 kHz is 300.
  static constexpr std::size_t kCapacity = 512;

  explicit DatagramDelayLine(std::uint64_t seed);

  /// A datagram entering the line at `now` (s) under `c`; false when it was dropped (loss, or
  /// the line full: counted apart). size ≤ kMaxDatagramSize.
  bool push(const std::uint8_t* data, std::size_t size, bool fromPeer, double now, const WireCondition& c) noexcept;

  /// The datagram with the earliest arrival time not after `now`, if any; its bytes stay valid
  /// until the next push or pop.
  struct Datagram {
    const std::uint8_t* data = nullptr;
    std::size_t size = 0;
    bool fromPeer = false;
  };
  bool pop(double now, Datagram& out) noexcept;

  std::size_t inFlight() const noexcept { return count_; }
  std::uint64_t lost() const noexcept { return lost_; }
  std::uint64_t overflowed() const noexcept { return overflowed_; }
  std::uint64_t delivered() const noexcept { return delivered_; }

 private:
  double draw() noexcept;  // uniform [0, 1), the same bits on every platform

  struct Slot {
    std::array<std::uint8_t, drivers::datagram::kMaxDatagramSize> bytes{};
    std::size_t size = 0;
    double arrival = 0.0;
    std::uint64_t order = 0;  // entry order: ties in arrival time leave as they came
    bool fromPeer = false;
    bool used = false;
  };
  std::unique_ptr<std::array<Slot, kCapacity>> slots_;
  std::array<std::uint8_t, drivers::datagram::kMaxDatagramSize> out_{};
  std::mt19937_64 rng_;
  std::size_t count_ = 0;
  std::uint64_t entered_ = 0;
  std::uint64_t lost_ = 0;
  std::uint64_t overflowed_ = 0;
  std::uint64_t delivered_ = 0;
};

}  // namespace isc::sim
