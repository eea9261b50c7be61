#pragma once
// CanTransport over a Linux SocketCAN raw socket (PF_CAN, CAN_RAW), non-blocking. The
// kernel filters what reaches us (CAN_RAW_FILTER: the EMCY, TPDO1 and heartbeat COB-IDs
// of the bus's nodes) and reports controller problems as error frames
// (CAN_RAW_ERR_FILTER): bus-off becomes CanIo::kBusOff, every other error frame and any
// remote request CanIo::kIgnored, so neither ends a tick's reading.
#include <linux/can.h>

#include <cstdint>
#include <span>
#include <string>

#include "drivers/can/can_transport.hpp"

namespace isc::drivers {

/// A frame as the kernel delivered it, into ours: ok (a data frame), busOff (an error
/// frame reporting bus-off), ignored (another error frame, a remote request, a frame of
/// the wrong size). Pure, so it is tested without a CAN interface.
CanIo fromKernelFrame(const can_frame& kernel, std::size_t bytesRead, CanFrame& out) noexcept;
/// Ours into the kernel's.
can_frame toKernelFrame(const CanFrame& frame) noexcept;

class SocketCanTransport final : public CanTransport {
 public:
  /// Opens and binds interfaceName (e.g. "can0"), receiving only the frames of `nodeIds`
  /// (empty: every frame). Throws std::runtime_error naming the interface and the cause (no
  /// kernel CAN support, no such interface) — start-up only.
  explicit SocketCanTransport(const std::string& interfaceName, std::span<const std::uint8_t> nodeIds = {});
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  CanIo send(const CanFrame& frame) noexcept override;
  CanIo receive(CanFrame& frame) noexcept override;

 private:
  int fd_ = -1;
};

}  // namespace isc::drivers
