#pragma once
// CanTransport over a Linux SocketCAN raw socket (PF_CAN, CAN_RAW), non-blocking.
#include <string>

#include "drivers/can/can_transport.hpp"

namespace isc::drivers {

class SocketCanTransport final : public CanTransport {
 public:
  /// Opens and binds interfaceName (e.g. "can0"). Throws std::runtime_error naming the
  /// interface and the cause (no kernel CAN support, no such interface) — start-up only.
  explicit SocketCanTransport(const std::string& interfaceName);
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  CanIo send(const CanFrame& frame) noexcept override;
  CanIo receive(CanFrame& frame) noexcept override;

 private:
  int fd_ = -1;
};

}  // namespace isc::drivers
