#pragma once
// The seam between a CAN protocol (CiA 402 bus) and the wire: SocketCAN on the cell,
// CAN over UDP to a gateway, an in-process bus with simulated nodes in tests. Both calls
// are non-blocking.
#include <cstdint>

#include "drivers/can/can_frame.hpp"

namespace isc::drivers {

enum class CanIo : std::uint8_t {
  ok,          ///< frame sent / frame received
  wouldBlock,  ///< send: the transmit queue is full; receive: no frame pending
  error,       ///< the interface failed (interface down, …)
  ignored,     ///< receive: a frame that is not a data frame (remote request, error frame): counted, read on
  busOff,      ///< the controller is bus-off (error frame, or a send refused for it): nothing reaches the drives
};

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  virtual CanIo send(const CanFrame& frame) noexcept = 0;
  virtual CanIo receive(CanFrame& frame) noexcept = 0;
};

}  // namespace isc::drivers
