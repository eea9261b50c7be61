// CAN over UDP (cannelloni format) between two ends on 127.0.0.1: what is accepted, what
// is dropped and counted, and a CiA 402 bus brought up over it. No timing is asserted: the
// clock is simulated and every datagram is waited for with a bounded poll (on this loaded
// machine a datagram to 127.0.0.1 takes µs to ms; up to 2 s are tolerated).
#include <gtest/gtest.h>
#include <time.h>

#include <array>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

#include "drivers/can/cannelloni_wire.hpp"
#include "drivers/can/udp_can_transport.hpp"
#include "drivers/common/udp_socket.hpp"
#include "drivers/sim/simulated_clock.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc::drivers {
namespace {

void sleepMs(int ms) {
  timespec t{0, ms * 1000000L};
  nanosleep(&t, nullptr);
}

/// Receives until something other than wouldBlock comes, at most ~2 s.
CanIo await(CanTransport& t, CanFrame& f) {
  for (int i = 0; i < 2000; ++i) {
    const CanIo r = t.receive(f);
    if (r != CanIo::kWouldBlock) return r;
    sleepMs(1);
  }
  return CanIo::kWouldBlock;
}

class UdpCan : public ::testing::Test {
 protected:
  void SetUp() override {
    // The raw peer plays the gateway: handcrafted datagrams, from a known port.
    peer_ = std::make_unique<UdpSocket>("127.0.0.1", 0);
    UdpCanConfig c;
    c.peerPort = peer_->localPort();
    c.resyncAfter = 0.05;
    transport_ = std::make_unique<UdpCanTransport>(c, clock_);
    to_ = makeAddress("127.0.0.1", transport_->localPort());
  }
  void sendRaw(const std::vector<std::uint8_t>& d, UdpSocket* from = nullptr) {
    ASSERT_TRUE((from ? from : peer_.get())->sendTo(to_, d.data(), d.size()));
  }
  std::vector<std::uint8_t> datagram(std::uint8_t seq, std::vector<cannelloni::WireFrame> frames) {
    std::vector<std::uint8_t> out(cannelloni::kMaxDatagram);
    out.resize(cannelloni::encode(seq, frames, out));
    return out;
  }
  static cannelloni::WireFrame wire(std::uint32_t id, std::uint8_t len) {
    cannelloni::WireFrame w;
    w.canId = id;
    w.len = len;
    for (std::uint8_t i = 0; i < len; ++i) w.data[i] = static_cast<std::uint8_t>(id + i);
    return w;
  }

  sim::SimulatedClock clock_{100.0};
  std::unique_ptr<UdpSocket> peer_;
  std::unique_ptr<UdpCanTransport> transport_;
  sockaddr_in to_{};
};

TEST_F(UdpCan, FramesOfOneDatagramAreHandedUpOneByOneInOrder) {
  sendRaw(datagram(5, {wire(0x181, 6), wire(0x701, 1), wire(0x80000000u | 0x1234, 3)}));
  CanFrame f;
  ASSERT_EQ(await(*transport_, f), CanIo::kOk);
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_EQ(f.dlc, 6);
  EXPECT_EQ(f.data[1], 0x82);
  ASSERT_EQ(transport_->receive(f), CanIo::kOk);
  EXPECT_EQ(f.id, 0x701u);
  ASSERT_EQ(transport_->receive(f), CanIo::kOk);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x1234u);
  EXPECT_EQ(transport_->receive(f), CanIo::kWouldBlock);
  EXPECT_EQ(transport_->counters().datagramsAccepted, 1u);
  EXPECT_EQ(transport_->counters().framesReceived, 3u);
}

TEST_F(UdpCan, SentFramesAreOneDatagramEachWithARisingSequence) {
  CanFrame f;
  f.id = 0x205;
  f.dlc = 6;
  f.data = {1, 2, 3, 4, 5, 6};
  ASSERT_EQ(transport_->send(f), CanIo::kOk);
  ASSERT_EQ(transport_->send(f), CanIo::kOk);
  std::array<std::uint8_t, 600> buf{};
  std::array<cannelloni::WireFrame, cannelloni::kMaxFrames> frames{};
  for (std::uint8_t expectSeq = 0; expectSeq < 2; ++expectSeq) {
    std::size_t n = 0;
    sockaddr_in from{};
    UdpSocket::Receive r = UdpSocket::Receive::kEmpty;
    for (int i = 0; i < 2000 && r == UdpSocket::Receive::kEmpty; ++i) {
      r = peer_->receive(buf.data(), buf.size(), n, from);
      if (r == UdpSocket::Receive::kEmpty) sleepMs(1);
    }
    ASSERT_EQ(r, UdpSocket::Receive::kDatagram);
    cannelloni::Header h;
    ASSERT_EQ(cannelloni::decode(std::span(buf.data(), n), h, frames), cannelloni::DecodeError::kNone);
    EXPECT_EQ(h.sequence, expectSeq);
    ASSERT_EQ(h.count, 1);
    EXPECT_EQ(frames[0].canId, 0x205u);
    EXPECT_EQ(frames[0].len, 6);
    EXPECT_EQ(frames[0].data[5], 6);
  }
  EXPECT_EQ(transport_->counters().datagramsSent, 2u);
}

TEST_F(UdpCan, AStrangersAndMalformedDatagramsAreDroppedAndCounted) {
  UdpSocket stranger("127.0.0.1", 0);
  sendRaw(datagram(1, {wire(0x181, 6)}), &stranger);
  auto bad = datagram(1, {wire(0x181, 6)});
  bad[4] = 2;  // count beyond the frames
  sendRaw(bad);
  sendRaw(datagram(1, {wire(0x182, 6)}));
  CanFrame f;
  EXPECT_EQ(await(*transport_, f), CanIo::kIgnored);  // the stranger's
  EXPECT_EQ(await(*transport_, f), CanIo::kIgnored);  // the malformed one
  ASSERT_EQ(await(*transport_, f), CanIo::kOk);
  EXPECT_EQ(f.id, 0x182u);
  EXPECT_EQ(transport_->counters().wrongPeer, 1u);
  EXPECT_EQ(transport_->counters().malformed, 1u);
  EXPECT_EQ(transport_->counters().lastError, cannelloni::DecodeError::kTruncated);
  EXPECT_EQ(transport_->counters().datagramsAccepted, 1u);
}

TEST_F(UdpCan, DuplicatesAndOldSequencesAreDroppedTheSequenceWrapsAndResyncsAfterSilence) {
  CanFrame f;
  sendRaw(datagram(254, {wire(0x181, 6)}));
  ASSERT_EQ(await(*transport_, f), CanIo::kOk);
  sendRaw(datagram(254, {wire(0x182, 6)}));  // a duplicate
  EXPECT_EQ(await(*transport_, f), CanIo::kIgnored);
  sendRaw(datagram(200, {wire(0x183, 6)}));  // behind
  EXPECT_EQ(await(*transport_, f), CanIo::kIgnored);
  sendRaw(datagram(1, {wire(0x184, 6)}));  // 254 -> 1: three ahead across the wrap
  ASSERT_EQ(await(*transport_, f), CanIo::kOk);
  EXPECT_EQ(f.id, 0x184u);
  EXPECT_EQ(transport_->counters().stale, 2u);
  EXPECT_EQ(transport_->counters().missing, 2u);  // 255 and 0, never seen
  // A restarted gateway counts from anywhere: after resyncAfter of silence it is taken.
  clock_.advance(0.051);
  sendRaw(datagram(0, {wire(0x185, 6)}));
  ASSERT_EQ(await(*transport_, f), CanIo::kOk);
  EXPECT_EQ(f.id, 0x185u);
  EXPECT_EQ(transport_->counters().resyncs, 1u);
}

TEST_F(UdpCan, RemoteRequestsAndErrorFramesAreNotDataBusOffIsReported) {
  sendRaw(datagram(1, {wire(cannelloni::kRtrFlag | 0x181, 0), wire(cannelloni::kErrFlag | cannelloni::kErrBusOff, 8),
                       wire(0x181, 6)}));
  CanFrame f;
  EXPECT_EQ(await(*transport_, f), CanIo::kIgnored);
  EXPECT_EQ(transport_->receive(f), CanIo::kBusOff);
  EXPECT_EQ(transport_->receive(f), CanIo::kOk);
  EXPECT_EQ(transport_->counters().ignoredFrames, 1u);
}

TEST_F(UdpCan, SendAndReceiveDoNotAllocate) {
  sendRaw(datagram(1, {wire(0x181, 6), wire(0x182, 6)}));
  CanFrame f;
  f.dlc = 8;
  sleepMs(5);
  test::NoAllocGuard guard;
  for (int i = 0; i < 4; ++i) {
    (void)transport_->receive(f);
    (void)transport_->send(f);
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

TEST(UdpCanConfigCheck, APeerPortAndASaneWindowAreRequired) {
  sim::SimulatedClock clock;
  UdpCanConfig c;
  EXPECT_THROW(UdpCanTransport(c, clock), std::invalid_argument);
  c.peerPort = 9;
  c.sequenceWindow = 200;
  EXPECT_THROW(UdpCanTransport(c, clock), std::invalid_argument);
  c.sequenceWindow = 64;
  c.localAddress = "not-an-address";
  EXPECT_THROW(UdpCanTransport(c, clock), std::runtime_error);
}

}  // namespace
}  // namespace isc::drivers
