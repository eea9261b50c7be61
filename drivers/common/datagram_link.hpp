#pragma once
// One end of a validated UDP datagram link: drains the socket each tick (bounded), drops
// and counts everything not exactly right, keeps the newest accepted payload, reports the
// link lost when no datagram was accepted for linkTimeout, and measures the round trip
// from the peer's echo of our own send times (docs/protocols.md).
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "drivers/common/datagram.hpp"
#include "drivers/common/link_acceptor.hpp"
#include "drivers/common/udp_socket.hpp"
#include "hal/clock.hpp"

namespace isc::drivers {

struct UdpLinkConfig {
  std::string localAddress = "127.0.0.1";  ///< the address to bind to (never 0.0.0.0 on the cell)
  std::uint16_t localPort = 0;  ///< 0: any free port (tests)
  std::string peerAddress = "127.0.0.1";
  std::uint16_t peerPort = 0;   ///< the only sender accepted, and where we send
  double linkTimeout = 0.05;    ///< s without an accepted datagram before the link is lost
  /// recvfrom calls per poll() at most (bounded tick). The receive buffer is kept smaller
  /// than this many datagrams, so reaching it means they arrive faster than they can be
  /// read: a flood (counted, and the state is not trusted that tick).
  int maxDatagramsPerTick = 64;
  /// SO_RCVBUF (bytes); 0: half the per-tick cap of datagrams (~1 KiB of kernel memory each,
  /// the kernel doubles the request), so a stall of a few ticks keeps the newest and a flood
  /// fills it instead of growing a backlog.
  int receiveBufferBytes = 0;
  std::uint64_t maxSequenceJump = 1u << 16;  ///< a sequence further ahead is refused (a minute at 1 kHz)
  std::optional<datagram::Key> key;          ///< authenticated mode: every datagram carries a MAC under it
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
  std::uint64_t badAuth = 0;   ///< MAC wrong or missing (authenticated mode), or a MAC where none is expected
  std::uint64_t stale = 0;     ///< sequence <= last accepted: duplicated, replayed, reordered, delayed
  std::uint64_t missing = 0;   ///< sequence numbers skipped within a session: lost (or late, then also stale)
  std::uint64_t tooFarAhead = 0;   ///< sequence beyond maxSequenceJump: refused (forged or corrupt)
  std::uint64_t otherSession = 0;  ///< another session while the current one is alive
  std::uint64_t restarts = 0;      ///< resynchronisations after a silence (a restarted sender)
  std::uint64_t badValue = 0;  ///< payload decodes to non-finite or out-of-range values
  /// badValue split by the protocol's reason, for links whose payload names one (the index is
  /// the protocol's enum, e.g. virtuose::wire::CommandReject; reasons beyond the last slot
  /// land in it). All zero on links without a classifier.
  std::array<std::uint64_t, 16> badValueByReason{};
  std::uint64_t receiveErrors = 0;
  std::uint64_t floods = 0;    ///< polls that reached maxDatagramsPerTick
  std::uint64_t sent = 0;
  std::uint64_t sendErrors = 0;
  std::uint64_t linkLostEvents = 0;  ///< transitions from up to lost
};

void countFrameError(datagram::FrameError e, LinkCounters& c) noexcept;
void countVerdict(LinkAcceptor::Verdict v, LinkCounters& c) noexcept;
/// A random non-zero session id for a sender starting now (start-up only).
std::uint32_t newSessionId();

/// Payload: the decoded type; decode(payloadBytes, out) returns false for bad values.
template <class Payload>
class DatagramLink {
 public:
  using Decoder = bool (*)(const std::uint8_t* payload, Payload& out) noexcept;
  /// Why decode refused a payload (the protocol's reason code); called only on a refusal.
  using Classifier = std::uint8_t (*)(const std::uint8_t* payload) noexcept;

  /// Throws std::invalid_argument for a bad configuration, std::runtime_error when the
  /// socket cannot be opened (start-up only).
  DatagramLink(const UdpLinkConfig& config, const hal::Clock& clock, datagram::FrameSpec rx, datagram::FrameSpec tx,
               Decoder decode, Classifier classify = nullptr)
      : config_(config),
        clock_(clock),
        socket_(config.localAddress, config.localPort,
                config.receiveBufferBytes > 0 ? config.receiveBufferBytes : config.maxDatagramsPerTick * 256),
        peer_(makeAddress(config.peerAddress, config.peerPort)),
        rx_(rx),
        tx_(tx),
        decode_(decode),
        classify_(classify),
        acceptor_(config.linkTimeout, config.maxSequenceJump),
        session_(newSessionId()) {
    if (!(config.linkTimeout > 0.0) || config.maxDatagramsPerTick < 1 || config.peerPort == 0 ||
        config.maxSequenceJump < 1 || tx.datagramSize(true) > datagram::kMaxDatagramSize ||
        rx.datagramSize(true) > datagram::kMaxDatagramSize) {
      throw std::invalid_argument("udp link to " + config.peerAddress + ":" + std::to_string(config.peerPort) +
                                  ": linkTimeout must be > 0, maxDatagramsPerTick and maxSequenceJump >= 1 and the "
                                  "peer port set");
    }
  }

  /// Drains at most maxDatagramsPerTick datagrams; true if a new payload was accepted.
  bool poll() noexcept {
    const double now = clock_.now();
    int taken = 0;
    int fresh = 0;
    for (; taken < config_.maxDatagramsPerTick; ++taken) {
      std::size_t size = 0;
      bool fromPeer = false;
      const auto r = take(buffer_.data(), size, fromPeer);
      if (r != UdpSocket::Receive::kDatagram) break;
      if (offer(buffer_.data(), size, fromPeer, now)) ++fresh;
    }
    settle(fresh, taken >= config_.maxDatagramsPerTick, now);
    return fresh > 0;
  }

  /// poll()'s pieces, for a device end that stands a simulated network between the socket
  /// and the link (isc-cell's wire faults, drivers/sim/datagram_delay_line.hpp): take() reads
  /// one datagram (out: kMaxDatagramSize bytes; size its real length), offer() judges it,
  /// settle() ends the poll (fresh: how many offer() took, the newest applied and the others
  /// superseded; flooded: the per-tick cap was reached).
  UdpSocket::Receive take(std::uint8_t* out, std::size_t& size, bool& fromPeer) noexcept {
    sockaddr_in from{};
    const auto r = socket_.receive(out, datagram::kMaxDatagramSize, size, from);
    if (r == UdpSocket::Receive::kError) ++counters_.receiveErrors;
    fromPeer = r == UdpSocket::Receive::kDatagram && sameEndpoint(from, peer_);
    return r;
  }
  void settle(int fresh, bool flooded, double now) noexcept {
    flooded_ = flooded;
    if (flooded_) ++counters_.floods;
    if (fresh > 0) {
      ++counters_.accepted;
      counters_.superseded += static_cast<std::uint64_t>(fresh - 1);
    }
    const bool up = acceptor_.up(now);
    if (wasUp_ && !up) ++counters_.linkLostEvents;
    wasUp_ = up;
  }

  /// One received datagram (`size` bytes, of which at most kMaxDatagramSize at data) from the
  /// configured peer or not, at `now`: validated, judged by session and sequence, and taken as
  /// the newest when it passes. poll()'s step per datagram (public for the fuzz harness).
  bool offer(const std::uint8_t* data, std::size_t size, bool fromPeer, double now) noexcept {
    ++counters_.received;
    if (!fromPeer) {
      ++counters_.wrongPeer;
      return false;
    }
    const datagram::Key* key = config_.key ? &*config_.key : nullptr;
    datagram::Header h;
    const datagram::FrameError e = datagram::decodeFrame(rx_, data, size, h, key);
    if (e != datagram::FrameError::kNone) {
      countFrameError(e, counters_);
      return false;
    }
    Payload p{};
    if (!decode_(data + datagram::kHeaderSize, p)) {
      ++counters_.badValue;
      if (classify_ != nullptr) {
        const std::size_t reason = classify_(data + datagram::kHeaderSize);
        const std::size_t last = counters_.badValueByReason.size() - 1;
        ++counters_.badValueByReason[reason < last ? reason : last];
      }
      return false;
    }
    const std::uint64_t previous = acceptor_.lastSequence();
    const LinkAcceptor::Verdict v = acceptor_.offer(h.session, h.sequence, now);
    countVerdict(v, counters_);
    if (!LinkAcceptor::accepted(v)) return false;
    if (v == LinkAcceptor::Verdict::kAccept) counters_.missing += h.sequence - previous - 1;  // at most maxJump − 1
    latest_ = p;
    peerTimestampNs_ = h.timestampNs;
    peerReceivedAt_ = now;
    if (h.echoTimestampNs != 0) {
      noteRoundTrip(now - static_cast<double>(h.echoTimestampNs) * 1e-9 - static_cast<double>(h.echoHoldNs) * 1e-9);
    }
    return true;
  }

  /// Encodes and sends one datagram to the peer (sequence incremented per call), echoing
  /// the newest accepted datagram's send time so the peer can measure the round trip.
  bool send(const std::uint8_t* payload) noexcept {
    std::array<std::uint8_t, datagram::kMaxDatagramSize> out{};
    return sendEncoded(out.data(), encode(payload, out.data()));
  }
  /// send()'s pieces: the datagram as it would go now (out: kMaxDatagramSize bytes; returns its
  /// size), and sending encoded bytes to the peer (counted as send() counts).
  std::size_t encode(const std::uint8_t* payload, std::uint8_t* out) noexcept {
    const double t = clock_.now();
    datagram::Header h;
    h.sequence = ++txSequence_;
    h.timestampNs = nanoseconds(t);
    h.session = session_;
    if (acceptor_.any()) {
      h.echoTimestampNs = peerTimestampNs_;
      const double hold = t - peerReceivedAt_;
      h.echoHoldNs = hold <= 0.0 ? 0u : hold >= 4.0 ? 0xFFFFFFFFu : static_cast<std::uint32_t>(hold * 1e9);
    }
    const datagram::Key* key = config_.key ? &*config_.key : nullptr;
    datagram::encodeFrame(tx_, h, payload, out, key);
    return tx_.datagramSize(key != nullptr);
  }
  bool sendEncoded(const std::uint8_t* data, std::size_t size) noexcept {
    if (!socket_.sendTo(peer_, data, size)) {
      ++counters_.sendErrors;
      return false;
    }
    ++counters_.sent;
    return true;
  }

  /// A datagram lost on the wire (a simulator's injected loss): its sequence number is used
  /// and nothing is sent, so the peer sees the gap a real loss leaves.
  void skipSequence() noexcept { ++txSequence_; }

  /// Up: a datagram accepted within linkTimeout, and no flood in the last poll.
  bool linkUp() const noexcept { return wasUp_ && !flooded_; }
  bool everAccepted() const noexcept { return acceptor_.any(); }
  const Payload& latest() const noexcept { return latest_; }
  std::uint64_t lastSequence() const noexcept { return acceptor_.lastSequence(); }
  double lastAcceptTime() const noexcept { return acceptor_.lastAccept(); }
  /// The largest round trip among the last kRoundTripWindow measured (s); < 0 before the first.
  double roundTrip() const noexcept { return roundTripMax_; }
  std::uint32_t session() const noexcept { return session_; }
  const LinkCounters& counters() const noexcept { return counters_; }
  std::uint16_t localPort() const noexcept { return socket_.localPort(); }

  static constexpr int kRoundTripWindow = 64;

 private:
  static std::uint64_t nanoseconds(double t) noexcept {
    return t > 0.0 ? static_cast<std::uint64_t>(t * 1e9) : 1u;  // 0 means "no echo" on the wire
  }
  /// Passivity needs the worst recent delay, not the average: the window's maximum.
  void noteRoundTrip(double rtt) noexcept {
    roundTrips_[static_cast<std::size_t>(roundTripHead_)] = rtt;
    roundTripHead_ = (roundTripHead_ + 1) % kRoundTripWindow;
    if (roundTripCount_ < kRoundTripWindow) ++roundTripCount_;
    double m = roundTrips_[0];
    for (int i = 1; i < roundTripCount_; ++i) m = roundTrips_[static_cast<std::size_t>(i)] > m ? roundTrips_[static_cast<std::size_t>(i)] : m;
    roundTripMax_ = m;
  }

  UdpLinkConfig config_;
  const hal::Clock& clock_;
  UdpSocket socket_;
  sockaddr_in peer_;
  datagram::FrameSpec rx_;
  datagram::FrameSpec tx_;
  Decoder decode_;
  Classifier classify_;
  LinkAcceptor acceptor_;
  std::uint32_t session_;
  // One byte more than any valid datagram would not do: MSG_TRUNC reports the real size.
  std::array<std::uint8_t, datagram::kMaxDatagramSize> buffer_{};
  Payload latest_{};
  std::uint64_t txSequence_ = 0;
  std::uint64_t peerTimestampNs_ = 0;
  double peerReceivedAt_ = 0.0;
  std::array<double, kRoundTripWindow> roundTrips_{};
  int roundTripHead_ = 0;
  int roundTripCount_ = 0;
  double roundTripMax_ = -1.0;
  bool wasUp_ = false;
  bool flooded_ = false;
  LinkCounters counters_{};
};

/// Reads an authentication key file: exactly 32 bytes, or 64 hex digits (and a newline);
/// a regular file owned by this user with no group or other permission (0600/0400).
/// Throws std::runtime_error naming the file and what is wrong (start-up only).
datagram::Key loadLinkKey(const std::string& path);

}  // namespace isc::drivers
