// cannelloni's UDP datagram format (drivers/can/cannelloni_wire.hpp), byte for byte
// against its spec (doc/udp_format.md of mguentner/cannelloni, format version 2).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "drivers/can/cannelloni_wire.hpp"

namespace isc::drivers::cannelloni {
namespace {

std::vector<std::uint8_t> encoded(std::uint8_t seq, const std::vector<WireFrame>& frames) {
  std::vector<std::uint8_t> out(kMaxDatagram);
  const std::size_t n = encode(seq, frames, out);
  out.resize(n);
  return out;
}

DecodeError decoded(const std::vector<std::uint8_t>& d, Header& h, std::array<WireFrame, kMaxFrames>& f) {
  return decode(d, h, f);
}

TEST(CannelloniWire, EncodesTheSpecsLayoutBigEndian) {
  CanFrame std11;
  std11.id = 0x203;
  std11.dlc = 2;
  std11.data = {0xAB, 0xCD};
  CanFrame ext;
  ext.id = 0x1ABCDEF0;
  ext.extended = true;
  ext.dlc = 0;
  const auto d = encoded(0x7E, {fromCanFrame(std11), fromCanFrame(ext)});
  const std::vector<std::uint8_t> want = {2, 0, 0x7E, 0x00, 0x02,               // version, DATA, seq, count
                                          0x00, 0x00, 0x02, 0x03, 2, 0xAB, 0xCD,  // can_id, len, data
                                          0x9A, 0xBC, 0xDE, 0xF0, 0};             // EFF flag | id, len 0
  EXPECT_EQ(d, want);
}

TEST(CannelloniWire, ADecodedDatagramGivesBackItsFrames) {
  std::vector<WireFrame> frames;
  for (std::uint8_t i = 0; i <= 8; ++i) {
    WireFrame w;
    w.canId = 0x180u + i;
    w.len = i;
    for (std::uint8_t k = 0; k < i; ++k) w.data[k] = static_cast<std::uint8_t>(i * 16 + k);
    frames.push_back(w);
  }
  const auto d = encoded(200, frames);
  Header h;
  std::array<WireFrame, kMaxFrames> out{};
  ASSERT_EQ(decoded(d, h, out), DecodeError::kNone);
  EXPECT_EQ(h.sequence, 200);
  ASSERT_EQ(h.count, frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(out[i].canId, frames[i].canId);
    EXPECT_EQ(out[i].len, frames[i].len);
    EXPECT_EQ(out[i].data, frames[i].data);
  }
}

TEST(CannelloniWire, FlagsMapLikeTheKernelsCanId) {
  CanFrame f;
  WireFrame w;
  w.canId = 0x80000000u | 0x12345u;
  w.len = 1;
  ASSERT_EQ(toCanFrame(w, f), CanIo::kOk);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x12345u);
  w.canId = 0x7FF | 0x0800;  // bits above the 11-bit id of a standard frame are not the id
  ASSERT_EQ(toCanFrame(w, f), CanIo::kOk);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(f.id, 0x7FFu);
  w.canId = kRtrFlag | 0x181;
  EXPECT_EQ(toCanFrame(w, f), CanIo::kIgnored);
  w.canId = kErrFlag | 0x004;  // controller problem
  EXPECT_EQ(toCanFrame(w, f), CanIo::kIgnored);
  w.canId = kErrFlag | kErrBusOff;
  EXPECT_EQ(toCanFrame(w, f), CanIo::kBusOff);
}

TEST(CannelloniWire, EveryMalformedDatagramIsRefusedWhole) {
  WireFrame w;
  w.canId = 0x181;
  w.len = 6;
  const auto good = encoded(1, {w, w});
  Header h;
  std::array<WireFrame, kMaxFrames> out{};
  ASSERT_EQ(decoded(good, h, out), DecodeError::kNone);

  EXPECT_EQ(decoded({2, 0, 1, 0}, h, out), DecodeError::kTooShort);
  auto bad = good;
  bad[0] = 1;
  EXPECT_EQ(decoded(bad, h, out), DecodeError::kBadVersion);
  bad = good;
  bad[1] = 1;  // ACK
  EXPECT_EQ(decoded(bad, h, out), DecodeError::kBadOpCode);
  bad = good;
  bad[4] = 3;  // count says 3, two present
  EXPECT_EQ(decoded(bad, h, out), DecodeError::kTruncated);
  bad = good;
  bad[4] = 1;  // count says 1, two present
  EXPECT_EQ(decoded(bad, h, out), DecodeError::kTrailingBytes);
  bad = good;
  bad[3] = 0xFF;
  EXPECT_EQ(decoded(bad, h, out), DecodeError::kTooManyFrames);
  bad = good;
  bad[9] = 0x80 | 6;  // CAN FD
  EXPECT_EQ(decoded(bad, h, out), DecodeError::kCanFd);
  bad = good;
  bad[9] = 9;
  EXPECT_EQ(decoded(bad, h, out), DecodeError::kBadLength);
  bad = good;
  bad.pop_back();
  EXPECT_EQ(decoded(bad, h, out), DecodeError::kTruncated);
  std::vector<std::uint8_t> huge(kMaxDatagram + 1, 0);
  huge[0] = 2;
  EXPECT_EQ(decoded(huge, h, out), DecodeError::kTooLong);
  // An empty DATA datagram is valid and carries nothing.
  EXPECT_EQ(decoded({2, 0, 9, 0, 0}, h, out), DecodeError::kNone);
  EXPECT_EQ(h.count, 0);
}

TEST(CannelloniWire, EncodeRefusesWhatDoesNotFit) {
  WireFrame w;
  w.len = 8;
  std::array<std::uint8_t, 10> tiny{};
  EXPECT_EQ(encode(0, std::span(&w, 1), tiny), 0u);
  w.len = 9;
  std::array<std::uint8_t, 64> room{};
  EXPECT_EQ(encode(0, std::span(&w, 1), room), 0u);
}

}  // namespace
}  // namespace isc::drivers::cannelloni
