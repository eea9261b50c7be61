// CRC-32, little-endian codec and the datagram framing: round trips and every
// rejection.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "drivers/common/crc32.hpp"
#include "drivers/common/datagram.hpp"
#include "drivers/common/datagram_link.hpp"
#include "drivers/common/link_acceptor.hpp"
#include "drivers/common/little_endian.hpp"
#include "drivers/joint_udp/joint_udp_wire.hpp"
#include "drivers/virtuose/virtuose_wire.hpp"

namespace isc::drivers {
namespace {

TEST(Crc32, MatchesTheStandardCheckValue) {
  const char* text = "123456789";
  std::array<std::uint8_t, 9> bytes{};
  std::memcpy(bytes.data(), text, 9);
  EXPECT_EQ(crc32(bytes.data(), bytes.size()), 0xCBF43926u);
  static_assert(crc32(nullptr, 0) == 0u);
}

TEST(LittleEndian, WritesLeastSignificantByteFirstAndRoundTrips) {
  std::array<std::uint8_t, 32> b{};
  le::Writer w(b.data());
  w.u16(0x1234);
  w.u32(0xA1B2C3D4u);
  w.u64(0x0102030405060708ull);
  w.i32(-2);
  w.f64(-1.25);
  ASSERT_EQ(w.size(), 26u);
  EXPECT_EQ(b[0], 0x34);
  EXPECT_EQ(b[1], 0x12);
  EXPECT_EQ(b[2], 0xD4);
  EXPECT_EQ(b[5], 0xA1);
  EXPECT_EQ(b[6], 0x08);
  EXPECT_EQ(b[13], 0x01);
  le::Reader r(b.data());
  EXPECT_EQ(r.u16(), 0x1234);
  EXPECT_EQ(r.u32(), 0xA1B2C3D4u);
  EXPECT_EQ(r.u64(), 0x0102030405060708ull);
  EXPECT_EQ(r.i32(), -2);
  EXPECT_EQ(r.f64(), -1.25);
}

constexpr datagram::FrameSpec kSpec{0x11223344u, 7, 8};
constexpr std::size_t kFrame = 60;  // 48 header + 8 payload + 4 CRC
static_assert(kSpec.datagramSize() == kFrame);
static_assert(kSpec.datagramSize(true) == 72);  // 16-byte MAC

datagram::Header headerFor(std::uint64_t sequence) {
  datagram::Header h;
  h.sequence = sequence;
  h.timestampNs = 123456789;
  h.echoTimestampNs = 987654321;
  h.echoHoldNs = 4321;
  h.session = 0xC0FFEEu;
  return h;
}

std::array<std::uint8_t, kFrame> goodFrame() {
  std::array<std::uint8_t, 8> payload{1, 2, 3, 4, 5, 6, 7, 8};
  std::array<std::uint8_t, kFrame> f{};
  datagram::encodeFrame(kSpec, headerFor(42), payload.data(), f.data());
  return f;
}

void reseal(std::array<std::uint8_t, kFrame>& f) {
  le::Writer t(f.data() + 56);
  t.u32(crc32(f.data(), 56));
}

TEST(Datagram, RoundTripsHeaderAndPayload) {
  auto f = goodFrame();
  datagram::Header h;
  ASSERT_EQ(datagram::decodeFrame(kSpec, f.data(), f.size(), h), datagram::FrameError::kNone);
  EXPECT_EQ(h.sequence, 42u);
  EXPECT_EQ(h.timestampNs, 123456789u);
  EXPECT_EQ(h.echoTimestampNs, 987654321u);
  EXPECT_EQ(h.echoHoldNs, 4321u);
  EXPECT_EQ(h.session, 0xC0FFEEu);
  EXPECT_EQ(h.version, datagram::kVersion);
  EXPECT_EQ(h.flags, 0);
  EXPECT_EQ(f[datagram::kHeaderSize + 7], 8);
}

TEST(Datagram, RejectsEveryMalformedForm) {
  datagram::Header h;
  auto f = goodFrame();
  EXPECT_EQ(datagram::decodeFrame(kSpec, f.data(), f.size() - 1, h), datagram::FrameError::kBadSize);
  EXPECT_EQ(datagram::decodeFrame(kSpec, f.data(), 0, h), datagram::FrameError::kBadSize);
  std::array<std::uint8_t, kFrame + 1> longer{};
  std::memcpy(longer.data(), f.data(), f.size());
  EXPECT_EQ(datagram::decodeFrame(kSpec, longer.data(), longer.size(), h), datagram::FrameError::kBadSize);

  auto magic = goodFrame();
  magic[0] ^= 0x01;
  reseal(magic);
  EXPECT_EQ(datagram::decodeFrame(kSpec, magic.data(), magic.size(), h), datagram::FrameError::kBadMagic);

  for (std::size_t byte = 4; byte < f.size(); ++byte) {  // any flipped bit after the magic
    auto c = goodFrame();
    c[byte] ^= 0x40;
    EXPECT_EQ(datagram::decodeFrame(kSpec, c.data(), c.size(), h), datagram::FrameError::kBadChecksum) << byte;
  }

  auto version = goodFrame();
  version[4] = 1;  // the protocol before sessions and echoes
  reseal(version);
  EXPECT_EQ(datagram::decodeFrame(kSpec, version.data(), version.size(), h), datagram::FrameError::kBadVersion);

  auto type = goodFrame();
  type[6] = 8;
  reseal(type);
  EXPECT_EQ(datagram::decodeFrame(kSpec, type.data(), type.size(), h), datagram::FrameError::kBadType);

  auto size = goodFrame();
  size[40] = 9;  // payloadSize field disagrees with the type's size
  reseal(size);
  EXPECT_EQ(datagram::decodeFrame(kSpec, size.data(), size.size(), h), datagram::FrameError::kBadType);

  auto flagged = goodFrame();
  flagged[42] = 1;  // claims a MAC it does not carry
  reseal(flagged);
  EXPECT_EQ(datagram::decodeFrame(kSpec, flagged.data(), flagged.size(), h), datagram::FrameError::kBadAuth);
}

TEST(Datagram, AuthenticatedFramesNeedTheKeyAndAnyChangeBreaksTheMac) {
  datagram::Key key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(3 * i + 1);
  datagram::Key other = key;
  other[7] ^= 1;
  std::array<std::uint8_t, 8> payload{1, 2, 3, 4, 5, 6, 7, 8};
  std::array<std::uint8_t, 72> f{};
  datagram::encodeFrame(kSpec, headerFor(5), payload.data(), f.data(), &key);
  datagram::Header h;
  ASSERT_EQ(datagram::decodeFrame(kSpec, f.data(), f.size(), h, &key), datagram::FrameError::kNone);
  EXPECT_EQ(h.flags, datagram::kFlagAuthenticated);
  EXPECT_EQ(datagram::decodeFrame(kSpec, f.data(), f.size(), h, &other), datagram::FrameError::kBadAuth);
  EXPECT_EQ(datagram::decodeFrame(kSpec, f.data(), f.size(), h), datagram::FrameError::kBadSize);  // plain receiver
  for (std::size_t byte = 4; byte < f.size(); ++byte) {
    auto c = f;
    c[byte] ^= 0x01;
    EXPECT_EQ(datagram::decodeFrame(kSpec, c.data(), c.size(), h, &key), datagram::FrameError::kBadAuth) << byte;
  }
  auto plain = goodFrame();  // a CRC frame can never pass for an authenticated one
  EXPECT_EQ(datagram::decodeFrame(kSpec, plain.data(), plain.size(), h, &key), datagram::FrameError::kBadSize);
}

TEST(LinkAcceptor, SequencesIncreaseWithinASessionAndAJumpFarAheadIsRefused) {
  LinkAcceptor a(0.05, 1000);
  EXPECT_EQ(a.offer(7, 1, 0.0), LinkAcceptor::Verdict::kAcceptFirst);
  EXPECT_EQ(a.offer(7, 2, 0.001), LinkAcceptor::Verdict::kAccept);
  EXPECT_EQ(a.offer(7, 2, 0.002), LinkAcceptor::Verdict::kStale);
  EXPECT_EQ(a.offer(7, 1, 0.002), LinkAcceptor::Verdict::kStale);
  EXPECT_EQ(a.offer(7, ~std::uint64_t{0}, 0.003), LinkAcceptor::Verdict::kTooFarAhead);  // forged 2^64 - 1
  EXPECT_EQ(a.offer(7, 3, 0.004), LinkAcceptor::Verdict::kAccept);  // the genuine sender is not locked out
  EXPECT_EQ(a.offer(7, 1003, 0.005), LinkAcceptor::Verdict::kAccept);  // a jump within the bound (lost datagrams)
  EXPECT_EQ(a.lastSequence(), 1003u);
}

TEST(LinkAcceptor, AnotherSessionTakesOverOnlyAfterTheCurrentOneFellSilent) {
  LinkAcceptor a(0.05, 1000);
  a.offer(7, 100, 0.0);
  EXPECT_EQ(a.offer(9, 1, 0.01), LinkAcceptor::Verdict::kOtherSession);  // a stranger, the link alive
  EXPECT_EQ(a.offer(7, 101, 0.02), LinkAcceptor::Verdict::kAccept);
  // The device reboots: its old session stops, the new one starts from 1.
  EXPECT_EQ(a.offer(9, 1, 0.06), LinkAcceptor::Verdict::kOtherSession);
  EXPECT_TRUE(a.up(0.06));
  EXPECT_FALSE(a.up(0.0705));
  EXPECT_EQ(a.offer(9, 2, 0.071), LinkAcceptor::Verdict::kAcceptResync);
  EXPECT_EQ(a.session(), 9u);
  EXPECT_EQ(a.offer(9, 3, 0.072), LinkAcceptor::Verdict::kAccept);
  EXPECT_EQ(a.offer(7, 102, 0.073), LinkAcceptor::Verdict::kOtherSession);  // the old one is gone for good
}

TEST(LinkAcceptor, AForgedDatagramCannotHoldTheLinkLongerThanOneTimeout) {
  LinkAcceptor a(0.05, 1000);
  a.offer(7, 10, 0.0);
  // A silence lets a forger in, with the genuine session id and a huge sequence...
  EXPECT_EQ(a.offer(7, 500000, 0.06), LinkAcceptor::Verdict::kAcceptResync);
  // ...the genuine sender's next datagrams are stale for one timeout, then taken again.
  EXPECT_EQ(a.offer(7, 11, 0.07), LinkAcceptor::Verdict::kStale);
  EXPECT_EQ(a.offer(7, 60, 0.111), LinkAcceptor::Verdict::kAcceptResync);
  EXPECT_EQ(a.offer(7, 61, 0.112), LinkAcceptor::Verdict::kAccept);
}

TEST(VirtuoseWire, StateAndCommandRoundTripAndRejectBadValues) {
  namespace w = virtuose::wire;
  w::StatePayload s{{0.01, -0.02, 0.03, 0.4}, {1, 2, 3, 4}, w::kButtonDeadman, w::kDeviceOk, {}};
  std::array<std::uint8_t, sizeof(w::StatePayload)> b{};
  w::encodeState(s, b.data());
  w::StatePayload back{};
  ASSERT_TRUE(w::decodeState(b.data(), back));
  EXPECT_EQ(back.position[3], 0.4);
  EXPECT_EQ(back.velocity[2], 3.0);
  EXPECT_EQ(back.buttons, w::kButtonDeadman);

  s.velocity[1] = std::numeric_limits<double>::quiet_NaN();
  w::encodeState(s, b.data());
  EXPECT_FALSE(w::decodeState(b.data(), back));
  s.velocity[1] = 0.0;
  s.buttons = 0x80;
  w::encodeState(s, b.data());
  EXPECT_FALSE(w::decodeState(b.data(), back));
  s.buttons = 0;
  s.deviceStatus = 9;
  w::encodeState(s, b.data());
  EXPECT_FALSE(w::decodeState(b.data(), back));

  w::CommandPayload c{};
  c.force[0] = 1.5;
  c.force[1] = -2.5;
  c.force[2] = 3.5;
  c.force[3] = 0.25;
  c.flags = w::kFlagForcesEnabled;
  std::array<std::uint8_t, sizeof(w::CommandPayload)> cb{};
  w::encodeCommand(c, cb.data());
  w::CommandPayload cback{};
  ASSERT_TRUE(w::decodeCommand(cb.data(), cback));
  EXPECT_EQ(cback.force[3], 0.25);
  c.force[0] = std::numeric_limits<double>::infinity();
  w::encodeCommand(c, cb.data());
  EXPECT_FALSE(w::decodeCommand(cb.data(), cback));
  c.force[0] = 0;
  c.flags = 4;
  w::encodeCommand(c, cb.data());
  EXPECT_FALSE(w::decodeCommand(cb.data(), cback));
}

TEST(JointUdpWire, StateAndCommandRoundTripAndRejectBadValues) {
  namespace w = joint_udp::wire;
  w::StatePayload s{{0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, {-1, -2, -3, -4, -5, -6}, {0, 1, 2, 3, 1, 1}, {}};
  std::array<std::uint8_t, sizeof(w::StatePayload)> b{};
  w::encodeState(s, b.data());
  w::StatePayload back{};
  ASSERT_TRUE(w::decodeState(b.data(), back));
  EXPECT_EQ(back.position[5], 0.6);
  EXPECT_EQ(back.velocity[0], -1.0);
  EXPECT_EQ(back.status[3], w::kQuickStop);
  s.status[4] = 4;  // linkLost is host-side only
  w::encodeState(s, b.data());
  EXPECT_FALSE(w::decodeState(b.data(), back));

  w::CommandPayload c{{1, 2, 3, 4, 5, 6}, w::kModeEnable, 3, {}};
  std::array<std::uint8_t, sizeof(w::CommandPayload)> cb{};
  w::encodeCommand(c, cb.data());
  w::CommandPayload cback{};
  ASSERT_TRUE(w::decodeCommand(cb.data(), cback));
  EXPECT_EQ(cback.mode, w::kModeEnable);
  EXPECT_EQ(cback.faultResetCount, 3);
  c.mode = 3;
  w::encodeCommand(c, cb.data());
  EXPECT_FALSE(w::decodeCommand(cb.data(), cback));
  c.mode = 0;
  c.target[2] = -std::numeric_limits<double>::infinity();
  w::encodeCommand(c, cb.data());
  EXPECT_FALSE(w::decodeCommand(cb.data(), cback));
}

TEST(LinkKey, IsReadOnlyFromAPrivateFileOfTheRightLength) {
  char dirTemplate[] = "/tmp/isc-key-test-XXXXXX";
  ASSERT_NE(mkdtemp(dirTemplate), nullptr);
  const std::string dir = dirTemplate;
  auto write = [&](const std::string& name, const std::string& bytes, mode_t mode) {
    const std::string path = dir + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
    chmod(path.c_str(), mode);
    return path;
  };
  const std::string hex = "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff";
  const datagram::Key fromHex = loadLinkKey(write("hex.key", hex + "\n", 0600));
  EXPECT_EQ(fromHex[1], 0x11);
  EXPECT_EQ(fromHex[31], 0xff);
  const datagram::Key raw = loadLinkKey(write("raw.key", std::string(32, '\x7f'), 0400));
  EXPECT_EQ(raw[0], 0x7f);
  const struct {
    std::string path;
    const char* says;
  } bad[] = {
      {write("group.key", hex, 0640), "readable or writable by others"},
      {write("short.key", hex.substr(0, 40), 0600), "exactly 32 bytes"},
      {write("nothex.key", std::string(64, 'z'), 0600), "exactly 32 bytes"},
      {dir, "not a regular file"},
      {dir + "/absent.key", "cannot open"},
  };
  for (const auto& b : bad) {
    try {
      loadLinkKey(b.path);
      ADD_FAILURE() << "accepted " << b.path;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(b.says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(b.path), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace isc::drivers
