#include "drivers/sim/datagram_delay_line.hpp"

#include <cstring>

namespace isc::sim {

DatagramDelayLine::DatagramDelayLine(std::uint64_t seed)
    : slots_(std::make_unique<std::array<Slot, kCapacity>>()), rng_(seed) {}

double DatagramDelayLine::draw() noexcept {
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;
}

bool DatagramDelayLine::push(const std::uint8_t* data, std::size_t size, bool fromPeer, double now,
                             const WireCondition& c) noexcept {
  // The draws are made whatever happens next, so a run's losses do not depend on the capacity.
  const bool drop = c.loss > 0.0 && draw() < c.loss;
  const double jitter = c.jitter > 0.0 ? c.jitter * draw() : 0.0;
  if (drop) {
    ++lost_;
    return false;
  }
  if (count_ >= kCapacity || size > drivers::datagram::kMaxDatagramSize) {
    ++overflowed_;
    return false;
  }
  for (Slot& s : *slots_) {
    if (s.used) continue;
    std::memcpy(s.bytes.data(), data, size);
    s.size = size;
    s.arrival = now + (c.delay > 0.0 ? c.delay : 0.0) + jitter;
    s.order = entered_++;
    s.fromPeer = fromPeer;
    s.used = true;
    ++count_;
    return true;
  }
  ++overflowed_;  // unreachable while count_ is right
  return false;
}

bool DatagramDelayLine::pop(double now, Datagram& out) noexcept {
  if (count_ == 0) return false;
  Slot* best = nullptr;
  for (Slot& s : *slots_) {
    if (!s.used || s.arrival > now + 1e-12) continue;
    if (best == nullptr || s.arrival < best->arrival || (s.arrival == best->arrival && s.order < best->order)) best = &s;
  }
  if (best == nullptr) return false;
  std::memcpy(out_.data(), best->bytes.data(), best->size);
  out.data = out_.data();
  out.size = best->size;
  out.fromPeer = best->fromPeer;
  best->used = false;
  --count_;
  ++delivered_;
  return true;
}

}  // namespace isc::sim
