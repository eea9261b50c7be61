#include "drivers/can/udp_can_transport.hpp"

#include <cerrno>
#include <span>
#include <stdexcept>

namespace isc::drivers {

namespace {
UdpCanConfig checked(const UdpCanConfig& c) {
  if (!(c.resyncAfter > 0.0) || c.sequenceWindow < 1 || c.sequenceWindow > 127 || c.peerPort == 0) {
    throw std::invalid_argument("CAN over UDP " + c.localAddress + ":" + std::to_string(c.localPort) +
                                ": needs a peer port, resyncAfter > 0 and a sequence window in 1..127");
  }
  return c;
}
}  // namespace

UdpCanTransport::UdpCanTransport(const UdpCanConfig& config, const hal::Clock& clock)
    : config_(checked(config)),
      clock_(clock),
      socket_(config.localAddress, config.localPort),
      peer_(makeAddress(config.peerAddress, config.peerPort)) {}

CanIo UdpCanTransport::send(const CanFrame& frame) noexcept {
  const cannelloni::WireFrame wire = cannelloni::fromCanFrame(frame);
  std::array<std::uint8_t, cannelloni::kHeaderSize + cannelloni::kFrameHeaderSize + 8> out{};
  const std::size_t n = cannelloni::encode(sendSequence_, std::span(&wire, 1), out);
  if (n == 0) {
    ++counters_.sendErrors;
    return CanIo::kError;
  }
  if (!socket_.sendTo(peer_, out.data(), n)) {
    const int err = errno;
    ++counters_.sendErrors;
    return (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) ? CanIo::kWouldBlock : CanIo::kError;
  }
  ++sendSequence_;
  ++counters_.datagramsSent;
  return CanIo::kOk;
}

CanIo UdpCanTransport::hand(CanFrame& frame) noexcept {
  const CanIo r = cannelloni::toCanFrame(frames_[next_++], frame);
  ++counters_.framesReceived;
  if (r == CanIo::kIgnored) ++counters_.ignoredFrames;
  return r;
}

CanIo UdpCanTransport::receive(CanFrame& frame) noexcept {
  if (next_ < count_) return hand(frame);
  std::size_t size = 0;
  sockaddr_in from{};
  const UdpSocket::Receive r = socket_.receive(buffer_.data(), buffer_.size(), size, from);
  if (r == UdpSocket::Receive::kEmpty) return CanIo::kWouldBlock;
  if (r == UdpSocket::Receive::kError) {
    ++counters_.receiveErrors;
    return CanIo::kError;
  }
  ++counters_.datagramsReceived;
  if (!sameEndpoint(from, peer_)) {
    ++counters_.wrongPeer;
    return CanIo::kIgnored;
  }
  cannelloni::Header h;
  const cannelloni::DecodeError e =
      size > cannelloni::kMaxDatagram ? cannelloni::DecodeError::kTooLong
                                      : cannelloni::decode(std::span(buffer_.data(), size), h, frames_);
  if (e != cannelloni::DecodeError::kNone) {
    ++counters_.malformed;
    counters_.lastError = e;
    return CanIo::kIgnored;
  }
  const double now = clock_.now();
  if (haveSequence_) {
    if (now - lastAccepted_ <= config_.resyncAfter) {
      const auto ahead = static_cast<std::uint8_t>(h.sequence - lastSequence_);
      if (ahead == 0 || ahead > config_.sequenceWindow) {
        ++counters_.stale;
        return CanIo::kIgnored;
      }
      counters_.missing += ahead - 1u;
    } else {
      ++counters_.resyncs;
    }
  }
  haveSequence_ = true;
  lastSequence_ = h.sequence;
  lastAccepted_ = now;
  ++counters_.datagramsAccepted;
  count_ = h.count;
  next_ = 0;
  if (count_ == 0) return CanIo::kIgnored;
  return hand(frame);
}

}  // namespace isc::drivers
