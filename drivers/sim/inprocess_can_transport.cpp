#include "drivers/sim/inprocess_can_transport.hpp"

#include <stdexcept>

namespace isc::sim {

InProcessCanTransport::InProcessCanTransport(std::span<const Cia402SimNodeParams> nodes) {
  if (nodes.size() > kMaxNodes) throw std::invalid_argument("InProcessCanTransport: more than 8 simulated nodes");
  for (const Cia402SimNodeParams& p : nodes) nodes_[count_++] = Cia402SimNode(p);
}

drivers::CanIo InProcessCanTransport::send(const drivers::CanFrame& frame) noexcept {
  if (busOff_) return drivers::CanIo::kBusOff;
  for (std::size_t i = 0; i < count_; ++i) nodes_[i].onFrame(frame, *this);
  return drivers::CanIo::kOk;
}

drivers::CanIo InProcessCanTransport::receive(drivers::CanFrame& frame) noexcept {
  if (busOff_) return drivers::CanIo::kBusOff;
  if (size_ == 0) return drivers::CanIo::kWouldBlock;
  frame = queue_[head_];
  head_ = (head_ + 1) % kQueueCapacity;
  --size_;
  return drivers::CanIo::kOk;
}

void InProcessCanTransport::advance(double dt) noexcept {
  for (std::size_t i = 0; i < count_; ++i) nodes_[i].advance(dt, *this);
}

void InProcessCanTransport::deliver(const drivers::CanFrame& frame) noexcept {
  if (size_ == kQueueCapacity) {
    ++dropped_;
    return;
  }
  queue_[(head_ + size_) % kQueueCapacity] = frame;
  ++size_;
}

}  // namespace isc::sim
