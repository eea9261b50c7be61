#pragma once
// The seam between a CAN protocol (CiA 402 bus) and the wire: SocketCAN on the cell,
// CAN over UDP to a gateway, an in-process bus with simulated nodes in tests. Both calls
// are non-blocking.
#include <cstdint>

#include "drivers/can/can_frame.hpp"

namespace isc::drivers {

enum class CanIo : std::uint8_t {
  kOk,          ///< frame sent / frame received
  kWouldBlock,  ///< send: the transmit queue is full; receive: no frame pending
  kError,       ///< the interface failed (interface down, …)
  kIgnored,     ///< receive: a frame that is not a data frame (remote request, error frame): counted, read on
  kBusOff,      ///< the controller is bus-off (error frame, or a send refused for it): nothing reaches the drives
};

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  virtual CanIo send(const CanFrame& frame) noexcept = 0;
  virtual CanIo receive(CanFrame& frame) noexcept = 0;
};

}  // namespace isc::drivers
