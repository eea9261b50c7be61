#pragma once
// One end of a validated UDP datagram link: drains the socket each tick (bounded),
// drops and counts everything not exactly right, keeps the newest accepted payload,
// and reports the link lost when no datagram was accepted for linkTimeout.
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "drivers/common/datagram.hpp"
#include "drivers/common/udp_socket.hpp"
#include "hal/clock.hpp"

namespace isc::drivers {

struct UdpLinkConfig {
  std::string localAddress = "127.0.0.1";
  std::uint16_t localPort = 0;  ///< 0: any free port (tests)
  std::string peerAddress = "127.0.0.1";
  std::uint16_t peerPort = 0;   ///< the only sender accepted, and where we send
  double linkTimeout = 0.05;    ///< s without an accepted datagram before the link is lost
  int maxDatagramsPerTick = 8;  ///< recvfrom calls per poll() at most (bounded tick)
};

/// Why datagrams were dropped; every received datagram lands in exactly one of
/// accepted / superseded / a drop counter.
struct LinkCounters {
  std::uint64_t received = 0;    ///< datagrams taken from the socket
  std::uint64_t accepted = 0;    ///< applied (the newest valid of its tick)
  std::uint64_t superseded = 0;  ///< valid, but a newer one was accepted in the same tick
  std::uint64_t wrongPeer = 0;   ///< source address/port is not the configured peer
  std::uint64_t badSize = 0;     ///< shorter, longer (oversized) or not the size of the message type
  std::uint64_t badMagic = 0;
  std::uint64_t badChecksum = 0;
  std::uint64_t badVersion = 0;
  std::uint64_t badType = 0;
  std::uint64_t stale = 0;     ///< sequence <= last accepted: duplicated, replayed, reordered, delayed
  std::uint64_t badValue = 0;  ///< payload decodes to non-finite or out-of-range values
  std::uint64_t receiveErrors = 0;
  std::uint64_t sent = 0;
  std::uint64_t sendErrors = 0;
  std::uint64_t linkLostEvents = 0;  ///< transitions from up to lost
};

void countFrameError(datagram::FrameError e, LinkCounters& c) noexcept;

/// Payload: the decoded type; decode(payloadBytes, out) returns false for bad values.
template <class Payload>
class DatagramLink {
 public:
  using Decoder = bool (*)(const std::uint8_t* payload, Payload& out) noexcept;

  DatagramLink(const UdpLinkConfig& config, const hal::Clock& clock, datagram::FrameSpec rx, datagram::FrameSpec tx,
               Decoder decode)
      : config_(config),
        clock_(clock),
        socket_(config.localAddress, config.localPort),
        peer_(makeAddress(config.peerAddress, config.peerPort)),
        rx_(rx),
        tx_(tx),
        decode_(decode) {
    if (!(config.linkTimeout > 0.0) || config.maxDatagramsPerTick < 1 || config.peerPort == 0 ||
        tx.datagramSize() > datagram::kMaxDatagramSize || rx.datagramSize() > datagram::kMaxDatagramSize) {
      throw std::invalid_argument("udp link to " + config.peerAddress + ":" + std::to_string(config.peerPort) +
                                  ": linkTimeout must be > 0, maxDatagramsPerTick >= 1 and the peer port set");
    }
  }

  /// Throws std::invalid_argument for a bad configuration, std::runtime_error when the
  /// socket cannot be opened (start-up only).
  /// Drains at most maxDatagramsPerTick datagrams; true if a new payload was accepted.
  bool poll() noexcept {
    bool fresh = false;
    bool pendingValid = false;
    for (int i = 0; i < config_.maxDatagramsPerTick; ++i) {
      std::size_t size = 0;
      sockaddr_in from{};
      const auto r = socket_.receive(buffer_.data(), buffer_.size(), size, from);
      if (r == UdpSocket::Receive::empty) break;
      if (r == UdpSocket::Receive::error) {
        ++counters_.receiveErrors;
        break;
      }
      ++counters_.received;
      if (!sameEndpoint(from, peer_)) {
        ++counters_.wrongPeer;
        continue;
      }
      datagram::Header h;
      const datagram::FrameError e = datagram::decodeFrame(rx_, buffer_.data(), size, h);
      if (e != datagram::FrameError::none) {
        countFrameError(e, counters_);
        continue;
      }
      if (hasAccepted_ && h.sequence <= lastSequence_) {
        ++counters_.stale;
        continue;
      }
      Payload p{};
      if (!decode_(buffer_.data() + datagram::kHeaderSize, p)) {
        ++counters_.badValue;
        continue;
      }
      if (pendingValid) ++counters_.superseded;
      pendingValid = true;
      latest_ = p;
      lastSequence_ = h.sequence;
      hasAccepted_ = true;
      fresh = true;
    }
    const double now = clock_.now();
    if (fresh) {
      ++counters_.accepted;
      lastAcceptTime_ = now;
    }
    const bool up = hasAccepted_ && (now - lastAcceptTime_) <= config_.linkTimeout;
    if (wasUp_ && !up) ++counters_.linkLostEvents;
    wasUp_ = up;
    return fresh;
  }

  /// Encodes and sends one datagram to the peer (sequence incremented per call).
  bool send(const std::uint8_t* payload) noexcept {
    std::array<std::uint8_t, datagram::kMaxDatagramSize> out{};
    const double t = clock_.now();
    const auto ns = static_cast<std::uint64_t>(t > 0.0 ? t * 1e9 : 0.0);
    datagram::encodeFrame(tx_, ++txSequence_, ns, payload, out.data());
    if (!socket_.sendTo(peer_, out.data(), tx_.datagramSize())) {
      ++counters_.sendErrors;
      return false;
    }
    ++counters_.sent;
    return true;
  }

  bool linkUp() const noexcept { return wasUp_; }
  bool everAccepted() const noexcept { return hasAccepted_; }
  const Payload& latest() const noexcept { return latest_; }
  std::uint64_t lastSequence() const noexcept { return lastSequence_; }
  double lastAcceptTime() const noexcept { return lastAcceptTime_; }
  const LinkCounters& counters() const noexcept { return counters_; }
  std::uint16_t localPort() const noexcept { return socket_.localPort(); }

 private:
  UdpLinkConfig config_;
  const hal::Clock& clock_;
  UdpSocket socket_;
  sockaddr_in peer_;
  datagram::FrameSpec rx_;
  datagram::FrameSpec tx_;
  Decoder decode_;
  // One byte more than any valid datagram would not do: MSG_TRUNC reports the real size.
  std::array<std::uint8_t, datagram::kMaxDatagramSize> buffer_{};
  Payload latest_{};
  std::uint64_t lastSequence_ = 0;
  std::uint64_t txSequence_ = 0;
  double lastAcceptTime_ = 0.0;
  bool hasAccepted_ = false;
  bool wasUp_ = false;
  LinkCounters counters_{};
};

}  // namespace isc::drivers
