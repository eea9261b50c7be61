#pragma once
// Non-blocking IPv4 UDP socket (O_NONBLOCK). Opening throws std::runtime_error with
// the address in the message (start-up only); send/receive are noexcept and never block.
#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace isc::drivers {

/// Parses a dotted IPv4 address; throws std::runtime_error naming it if invalid.
sockaddr_in makeAddress(const std::string& ip, std::uint16_t port);
bool sameEndpoint(const sockaddr_in& a, const sockaddr_in& b) noexcept;

class UdpSocket {
 public:
  /// Binds to localAddress:localPort (port 0: the kernel picks one, see localPort()).
  /// receiveBuffer > 0 sets SO_RCVBUF (bytes; the kernel doubles it for its bookkeeping).
  UdpSocket(const std::string& localAddress, std::uint16_t localPort, int receiveBuffer = 0);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  std::uint16_t localPort() const noexcept { return port_; }

  enum class Receive : std::uint8_t { kDatagram, kEmpty, kError };
  /// One recvfrom(MSG_TRUNC): size is the datagram's real length, even when larger
  /// than capacity (then only capacity bytes are in buffer).
  Receive receive(std::uint8_t* buffer, std::size_t capacity, std::size_t& size, sockaddr_in& from) noexcept;
  bool sendTo(const sockaddr_in& to, const std::uint8_t* data, std::size_t size) noexcept;

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

}  // namespace isc::drivers
