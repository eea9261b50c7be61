#include "drivers/can/socketcan_transport.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace isc::drivers {

SocketCanTransport::SocketCanTransport(const std::string& name) {
  if (name.empty() || name.size() >= IFNAMSIZ) {
    throw std::runtime_error("'" + name + "': not a valid CAN interface name");
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) {
      throw std::runtime_error(name + ": the kernel has no CAN support (socket(PF_CAN) failed: " + std::strerror(err) +
                               "); load the can and can_raw modules or use the ethernet joint transport "
                               "(drivers/joint_udp)");
    }
    throw std::runtime_error(name + ": socket(PF_CAN) failed: " + std::strerror(err));
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, name.c_str(), name.size() + 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error(name + ": no such CAN interface (" + reason + "); check `ip link show " + name + "`");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error(name + ": bind failed (" + reason + ")");
  }
}

SocketCanTransport::~SocketCanTransport() {
  if (fd_ >= 0) ::close(fd_);
}

CanIo SocketCanTransport::send(const CanFrame& frame) noexcept {
  can_frame k{};
  k.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  k.can_dlc = frame.dlc > 8 ? 8 : frame.dlc;
  std::memcpy(k.data, frame.data.data(), k.can_dlc);
  const ssize_t n = ::write(fd_, &k, sizeof(k));
  if (n == static_cast<ssize_t>(sizeof(k))) return CanIo::ok;
  return (n < 0 && (errno == EAGAIN || errno == ENOBUFS)) ? CanIo::wouldBlock : CanIo::error;
}

CanIo SocketCanTransport::receive(CanFrame& frame) noexcept {
  can_frame k{};
  const ssize_t n = ::read(fd_, &k, sizeof(k));
  if (n < 0) return errno == EAGAIN ? CanIo::wouldBlock : CanIo::error;
  if (n != static_cast<ssize_t>(sizeof(k)) || (k.can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) return CanIo::wouldBlock;
  frame.extended = (k.can_id & CAN_EFF_FLAG) != 0;
  frame.id = frame.extended ? (k.can_id & CAN_EFF_MASK) : (k.can_id & CAN_SFF_MASK);
  frame.dlc = k.can_dlc > 8 ? 8 : k.can_dlc;
  std::memcpy(frame.data.data(), k.data, 8);
  return CanIo::ok;
}

}  // namespace isc::drivers
