#include "drivers/common/udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace isc::drivers {

sockaddr_in makeAddress(const std::string& ip, std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, ip.c_str(), &a.sin_addr) != 1) {
    throw std::runtime_error("invalid IPv4 address '" + ip + "'");
  }
  return a;
}

bool sameEndpoint(const sockaddr_in& a, const sockaddr_in& b) noexcept {
  return a.sin_family == b.sin_family && a.sin_port == b.sin_port && a.sin_addr.s_addr == b.sin_addr.s_addr;
}

UdpSocket::UdpSocket(const std::string& localAddress, std::uint16_t localPort, int receiveBuffer) {
  const sockaddr_in local = makeAddress(localAddress, localPort);
  const std::string where = localAddress + ":" + std::to_string(localPort);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error("udp " + where + ": socket failed: " + std::strerror(errno));
  if (receiveBuffer > 0 && ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receiveBuffer, sizeof receiveBuffer) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("udp " + where + ": SO_RCVBUF failed: " + reason);
  }
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("udp " + where + ": bind failed: " + reason);
  }
  sockaddr_in bound{};
  socklen_t len = sizeof(bound);
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("udp " + where + ": getsockname failed: " + reason);
  }
  port_ = ntohs(bound.sin_port);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

UdpSocket::Receive UdpSocket::receive(std::uint8_t* buffer, std::size_t capacity, std::size_t& size,
                                      sockaddr_in& from) noexcept {
  socklen_t len = sizeof(from);
  const ssize_t n =
      ::recvfrom(fd_, buffer, capacity, MSG_TRUNC | MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) return (errno == EAGAIN || errno == EWOULDBLOCK) ? Receive::kEmpty : Receive::kError;
  size = static_cast<std::size_t>(n);
  return Receive::kDatagram;
}

bool UdpSocket::sendTo(const sockaddr_in& to, const std::uint8_t* data, std::size_t size) noexcept {
  const ssize_t n = ::sendto(fd_, data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  return n == static_cast<ssize_t>(size);
}

}  // namespace isc::drivers
