// CiA 402 frames and state machine pieces: PDO round trips, statusword decoding.
#include <gtest/gtest.h>

#include "drivers/can/cia402.hpp"

namespace isc::drivers::cia402 {
namespace {

TEST(Cia402, StatuswordOfEveryStateDecodesBack) {
  for (State s : {State::kNotReadyToSwitchOn, State::kSwitchOnDisabled, State::kReadyToSwitchOn, State::kSwitchedOn,
                  State::kOperationEnabled, State::kQuickStopActive, State::kFaultReactionActive, State::kFault}) {
    EXPECT_EQ(decodeStatusword(statuswordOf(s)), s);
    // Manufacturer and unrelated bits (warning 7, remote 9, target reached 10) do not change the state.
    EXPECT_EQ(decodeStatusword(static_cast<std::uint16_t>(statuswordOf(s) | 0x0680)), s);
  }
  EXPECT_EQ(decodeStatusword(0x0237), State::kOperationEnabled);  // a typical drive's "remote, enabled"
  EXPECT_EQ(decodeStatusword(0x0008), State::kFault);
}

TEST(Cia402, PdosRoundTripLittleEndian) {
  const CanFrame r = makeRpdo1(5, {controlword::kEnableOperation, -123456});
  EXPECT_EQ(r.id, 0x205u);
  EXPECT_EQ(r.dlc, 6);
  EXPECT_EQ(r.data[0], 0x0F);
  EXPECT_EQ(r.data[1], 0x00);
  Rpdo1 rb{};
  ASSERT_TRUE(decodeRpdo1(r, rb));
  EXPECT_EQ(rb.targetPosition, -123456);
  const CanFrame t = makeTpdo1(5, {0x0237, 7654321});
  EXPECT_EQ(t.id, 0x185u);
  Tpdo1 tb{};
  ASSERT_TRUE(decodeTpdo1(t, tb));
  EXPECT_EQ(tb.statusword, 0x0237);
  EXPECT_EQ(tb.actualPosition, 7654321);
  CanFrame shortFrame = t;
  shortFrame.dlc = 5;
  EXPECT_FALSE(decodeTpdo1(shortFrame, tb));
  const CanFrame e = makeEmcy(5, {0x2310, 0x03});
  EXPECT_EQ(e.id, 0x085u);
  Emcy eb{};
  ASSERT_TRUE(decodeEmcy(e, eb));
  EXPECT_EQ(eb.errorCode, 0x2310);
  const CanFrame n = makeNmt(kNmtStart, 5);
  EXPECT_EQ(n.id, 0u);
  EXPECT_EQ(n.data[0], 0x01);
  EXPECT_EQ(n.data[1], 5);
  EXPECT_EQ(makeHeartbeat(5, kNmtOperational).id, 0x705u);
  EXPECT_EQ(makeSync().dlc, 0);
}

}  // namespace
}  // namespace isc::drivers::cia402
