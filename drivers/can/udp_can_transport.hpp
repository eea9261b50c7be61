#pragma once
// CanTransport over UDP in cannelloni's datagram format (drivers/can/cannelloni_wire.hpp):
// the firmware's end of a CAN/Ethernet gateway (cannelloni on a bench PC with vcan or a
// real CAN interface, or a hardware gateway speaking the same format), and the cell
// simulator's end of the same wire. Non-blocking; both calls are O(1).
//
// Outside input is validated before any frame of it is used: only datagrams from the
// configured peer address and port; the whole datagram must decode (version 2, DATA, the
// count matching the bytes exactly, classic frames of at most 8 bytes); the 8-bit sequence
// must advance by 1 … `sequenceWindow` (wrapping) over the last accepted one — duplicates,
// replays and reordered datagrams are dropped — and after `resyncAfter` without an accepted
// datagram any sequence is taken (a restarted gateway counts from anywhere). The format
// carries no timestamp: timeliness is the CiA 402 bus's (heartbeat and TPDO timeouts).
// Remote requests and error frames are reported as CanIo::kIgnored (bus-off: busOff),
// as SocketCAN's are.
#include <array>
#include <cstdint>
#include <string>

#include "drivers/can/can_transport.hpp"
#include "drivers/can/cannelloni_wire.hpp"
#include "drivers/common/udp_socket.hpp"
#include "hal/clock.hpp"

namespace isc::drivers {

struct UdpCanConfig {
  std::string localAddress = "127.0.0.1";  ///< bound, never a wildcard unless written
  std::uint16_t localPort = 0;             ///< 0: the kernel picks one (tests)
  std::string peerAddress = "127.0.0.1";
  std::uint16_t peerPort = 0;
  double resyncAfter = 0.05;        ///< s without an accepted datagram before any sequence is taken (> 0)
  std::uint8_t sequenceWindow = 64; ///< how far ahead (1..127) a sequence may jump (lost datagrams)
};

struct UdpCanCounters {
  std::uint64_t datagramsReceived = 0;  ///< every datagram read, valid or not
  std::uint64_t datagramsAccepted = 0;
  std::uint64_t datagramsSent = 0;
  std::uint64_t framesReceived = 0;     ///< frames handed up (data, remote and error frames)
  std::uint64_t wrongPeer = 0;
  std::uint64_t malformed = 0;          ///< did not decode (lastError says why)
  std::uint64_t stale = 0;              ///< sequence not ahead within the window
  std::uint64_t missing = 0;            ///< sequence numbers skipped (datagrams lost, or late and then stale)
  std::uint64_t resyncs = 0;            ///< a sequence taken after silence
  std::uint64_t ignoredFrames = 0;      ///< remote requests and error frames
  std::uint64_t sendErrors = 0;
  std::uint64_t receiveErrors = 0;
  cannelloni::DecodeError lastError = cannelloni::DecodeError::kNone;
};

class UdpCanTransport final : public CanTransport {
 public:
  /// Binds localAddress:localPort; throws std::runtime_error naming the address (start-up only).
  UdpCanTransport(const UdpCanConfig& config, const hal::Clock& clock);

  /// One datagram per frame, sent at once (the SYNC after the RPDOs keeps its order).
  CanIo send(const CanFrame& frame) noexcept override;
  /// The next frame of the last accepted datagram, or reads one datagram: an invalid or
  /// empty one is CanIo::kIgnored (read on), nothing pending CanIo::kWouldBlock.
  CanIo receive(CanFrame& frame) noexcept override;

  const UdpCanCounters& counters() const noexcept { return counters_; }
  /// A datagram lost on the wire (a simulator's injected loss): its sequence number is used
  /// and nothing is sent, so the peer sees the gap a real loss leaves.
  void skipSequence() noexcept { ++sendSequence_; }
  std::uint16_t localPort() const noexcept { return socket_.localPort(); }

 private:
  CanIo hand(CanFrame& frame) noexcept;

  UdpCanConfig config_;
  const hal::Clock& clock_;
  UdpSocket socket_;
  sockaddr_in peer_{};
  std::array<std::uint8_t, cannelloni::kMaxDatagram + 1> buffer_{};
  std::array<cannelloni::WireFrame, cannelloni::kMaxFrames> frames_{};
  std::size_t count_ = 0;
  std::size_t next_ = 0;
  std::uint8_t sendSequence_ = 0;
  std::uint8_t lastSequence_ = 0;
  bool haveSequence_ = false;
  double lastAccepted_ = 0.0;
  UdpCanCounters counters_{};
};

}  // namespace isc::drivers
