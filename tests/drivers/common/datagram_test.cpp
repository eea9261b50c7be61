// CRC-32, little-endian codec and the datagram framing: round trips and every
// rejection.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "drivers/common/crc32.hpp"
#include "drivers/common/datagram.hpp"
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

std::array<std::uint8_t, 44> goodFrame() {
  std::array<std::uint8_t, 8> payload{1, 2, 3, 4, 5, 6, 7, 8};
  std::array<std::uint8_t, 44> f{};
  datagram::encodeFrame(kSpec, 42, 123456789, payload.data(), f.data());
  return f;
}

void reseal(std::array<std::uint8_t, 44>& f) {
  le::Writer t(f.data() + 40);
  t.u32(crc32(f.data(), 40));
}

TEST(Datagram, RoundTripsHeaderAndPayload) {
  static_assert(kSpec.datagramSize() == 44);
  auto f = goodFrame();
  datagram::Header h;
  ASSERT_EQ(datagram::decodeFrame(kSpec, f.data(), f.size(), h), datagram::FrameError::none);
  EXPECT_EQ(h.sequence, 42u);
  EXPECT_EQ(h.timestampNs, 123456789u);
  EXPECT_EQ(h.version, datagram::kVersion);
  EXPECT_EQ(f[datagram::kHeaderSize + 7], 8);
}

TEST(Datagram, RejectsEveryMalformedForm) {
  datagram::Header h;
  auto f = goodFrame();
  EXPECT_EQ(datagram::decodeFrame(kSpec, f.data(), f.size() - 1, h), datagram::FrameError::badSize);
  EXPECT_EQ(datagram::decodeFrame(kSpec, f.data(), 0, h), datagram::FrameError::badSize);
  std::array<std::uint8_t, 45> longer{};
  std::memcpy(longer.data(), f.data(), f.size());
  EXPECT_EQ(datagram::decodeFrame(kSpec, longer.data(), longer.size(), h), datagram::FrameError::badSize);

  auto magic = goodFrame();
  magic[0] ^= 0x01;
  reseal(magic);
  EXPECT_EQ(datagram::decodeFrame(kSpec, magic.data(), magic.size(), h), datagram::FrameError::badMagic);

  for (std::size_t byte = 4; byte < f.size(); ++byte) {  // any flipped bit after the magic
    auto c = goodFrame();
    c[byte] ^= 0x40;
    EXPECT_EQ(datagram::decodeFrame(kSpec, c.data(), c.size(), h), datagram::FrameError::badChecksum) << byte;
  }

  auto version = goodFrame();
  version[4] = 2;
  reseal(version);
  EXPECT_EQ(datagram::decodeFrame(kSpec, version.data(), version.size(), h), datagram::FrameError::badVersion);

  auto type = goodFrame();
  type[6] = 8;
  reseal(type);
  EXPECT_EQ(datagram::decodeFrame(kSpec, type.data(), type.size(), h), datagram::FrameError::badType);

  auto size = goodFrame();
  size[24] = 9;  // payloadSize field disagrees with the type's size
  reseal(size);
  EXPECT_EQ(datagram::decodeFrame(kSpec, size.data(), size.size(), h), datagram::FrameError::badType);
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

  w::CommandPayload c{{1.5, -2.5, 3.5, 0.25}, w::kFlagForcesEnabled, 0};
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

}  // namespace
}  // namespace isc::drivers
