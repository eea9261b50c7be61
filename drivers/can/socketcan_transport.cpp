#include "drivers/can/socketcan_transport.hpp"

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "drivers/can/cia402.hpp"

namespace isc::drivers {

CanIo fromKernelFrame(const can_frame& k, std::size_t bytesRead, CanFrame& out) noexcept {
  if (bytesRead != sizeof(can_frame)) return CanIo::kIgnored;
  if ((k.can_id & CAN_ERR_FLAG) != 0) return (k.can_id & CAN_ERR_BUSOFF) != 0 ? CanIo::kBusOff : CanIo::kIgnored;
  if ((k.can_id & CAN_RTR_FLAG) != 0) return CanIo::kIgnored;
  out.extended = (k.can_id & CAN_EFF_FLAG) != 0;
  out.id = out.extended ? (k.can_id & CAN_EFF_MASK) : (k.can_id & CAN_SFF_MASK);
  out.dlc = k.can_dlc > 8 ? 8 : k.can_dlc;
  std::memcpy(out.data.data(), k.data, 8);
  return CanIo::kOk;
}

can_frame toKernelFrame(const CanFrame& frame) noexcept {
  can_frame k{};
  k.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  k.can_dlc = frame.dlc > 8 ? 8 : frame.dlc;
  std::memcpy(k.data, frame.data.data(), k.can_dlc);
  return k;
}

SocketCanTransport::SocketCanTransport(const std::string& name, std::span<const std::uint8_t> nodeIds) {
  if (name.empty() || name.size() >= IFNAMSIZ) {
    throw std::runtime_error("'" + name + "': not a valid CAN interface name");
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) {
      throw std::runtime_error(name + ": the kernel has no CAN support (socket(PF_CAN) failed: " + std::strerror(err) +
                               "); load the can and can_raw modules, or use transport = \"udp\" (CAN over UDP to a "
                               "gateway) or the ethernet joint interface (drivers/joint_udp)");
    }
    throw std::runtime_error(name + ": socket(PF_CAN) failed: " + std::strerror(err));
  }
  auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(name + ": " + what + " (" + reason + ")");
  };
  if (!nodeIds.empty()) {
    // Only what the bus reads: each node's EMCY, TPDO1, heartbeat and SDO answers (standard ids).
    std::vector<can_filter> filters;
    for (const std::uint8_t id : nodeIds) {
      for (const std::uint32_t base : {cia402::kEmcyBase, cia402::kTpdo1Base, cia402::kHeartbeatBase, cia402::kSdoTxBase}) {
        filters.push_back({base + id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
      }
    }
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
      fail("CAN_RAW_FILTER refused");
    }
  }
  const can_err_mask_t errors = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED | CAN_ERR_BUSERROR;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) != 0) fail("CAN_RAW_ERR_FILTER refused");
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, name.c_str(), name.size() + 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) {
    fail("no such CAN interface; check `ip link show " + name + "`");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) fail("bind failed");
}

SocketCanTransport::~SocketCanTransport() {
  if (fd_ >= 0) ::close(fd_);
}

CanIo SocketCanTransport::send(const CanFrame& frame) noexcept {
  const can_frame k = toKernelFrame(frame);
  const ssize_t n = ::write(fd_, &k, sizeof(k));
  if (n == static_cast<ssize_t>(sizeof(k))) return CanIo::kOk;
  if (n < 0 && (errno == EAGAIN || errno == ENOBUFS)) return CanIo::kWouldBlock;
  return n < 0 && errno == ENETDOWN ? CanIo::kBusOff : CanIo::kError;  // a bus-off controller takes the link down
}

CanIo SocketCanTransport::receive(CanFrame& frame) noexcept {
  can_frame k{};
  const ssize_t n = ::read(fd_, &k, sizeof(k));
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return CanIo::kWouldBlock;
    return errno == ENETDOWN ? CanIo::kBusOff : CanIo::kError;
  }
  return fromKernelFrame(k, static_cast<std::size_t>(n), frame);
}

}  // namespace isc::drivers
