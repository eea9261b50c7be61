#pragma once
// A CAN bus inside the process: the host side of CanTransport with simulated
// CiA 402 nodes on it. Frames the host sends reach every node at once; frames the
// nodes produce wait in a fixed-size receive queue. Deterministic: time advances only
// through advance(dt).
#include <array>
#include <cstddef>
#include <span>

#include "drivers/can/can_transport.hpp"
#include "drivers/sim/cia402_sim_node.hpp"

namespace isc::sim {

class InProcessCanTransport final : public drivers::CanTransport, private CanFrameSink {
 public:
  static constexpr std::size_t kMaxNodes = 8;
  static constexpr std::size_t kQueueCapacity = 256;

  /// Throws std::invalid_argument for more than kMaxNodes nodes (start-up only).
  explicit InProcessCanTransport(std::span<const Cia402SimNodeParams> nodes);

  drivers::CanIo send(const drivers::CanFrame& frame) noexcept override;
  drivers::CanIo receive(drivers::CanFrame& frame) noexcept override;

  /// Advances every node by dt (s).
  void advance(double dt) noexcept;

  Cia402SimNode& node(std::size_t i) noexcept { return nodes_[i]; }
  std::size_t nodeCount() const noexcept { return count_; }
  void injectFault(std::size_t i, std::uint16_t errorCode) noexcept { nodes_[i].injectFault(errorCode, *this); }
  /// While set, send() and receive() report drivers::CanIo::kBusOff.
  void setBusOff(bool off) noexcept { busOff_ = off; }
  std::size_t droppedFrames() const noexcept { return dropped_; }

 private:
  void deliver(const drivers::CanFrame& frame) noexcept override;

  std::array<Cia402SimNode, kMaxNodes> nodes_;
  std::size_t count_ = 0;
  std::array<drivers::CanFrame, kQueueCapacity> queue_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::size_t dropped_ = 0;
  bool busOff_ = false;
};

}  // namespace isc::sim
