// The simulated CiA 402 drive node (the device end of the CAN bus): its NMT and power state
// machine, driven frame by frame.
#include "drivers/sim/cia402_sim_node.hpp"

#include <gtest/gtest.h>

namespace isc::sim {
namespace {

using namespace drivers::cia402;  // the protocol's vocabulary: State, controlword, make*
using drivers::CanFrame;

struct Sink : CanFrameSink {
  void deliver(const CanFrame& f) noexcept override { last = f, ++count; }
  CanFrame last{};
  int count = 0;
};

TEST(Cia402SimNode, WalksThePowerStateMachineAndIgnoresPdosBeforeNmtStart) {
  Sink sink;
  Cia402SimNode node({3, 0.01, 1e6, 0.01, 0});
  node.onFrame(makeRpdo1(3, {controlword::kShutdown, 0}), sink);
  EXPECT_EQ(node.state(), State::kSwitchOnDisabled);  // pre-operational: PDO ignored
  node.onFrame(makeNmt(kNmtStart, 3), sink);
  EXPECT_EQ(node.nmtState(), kNmtOperational);
  node.onFrame(makeRpdo1(3, {controlword::kEnableOperation, 0}), sink);
  EXPECT_EQ(node.state(), State::kSwitchOnDisabled);  // no shortcut past ready to switch on
  node.onFrame(makeRpdo1(3, {controlword::kShutdown, 0}), sink);
  EXPECT_EQ(node.state(), State::kReadyToSwitchOn);
  node.onFrame(makeRpdo1(3, {controlword::kSwitchOn, 0}), sink);
  EXPECT_EQ(node.state(), State::kSwitchedOn);
  node.onFrame(makeRpdo1(3, {controlword::kEnableOperation, 0}), sink);
  EXPECT_EQ(node.state(), State::kOperationEnabled);
  node.onFrame(makeRpdo1(3, {controlword::kQuickStop, 0}), sink);
  EXPECT_EQ(node.state(), State::kQuickStopActive);
  node.onFrame(makeRpdo1(3, {controlword::kDisableVoltage, 0}), sink);
  EXPECT_EQ(node.state(), State::kSwitchOnDisabled);
  node.injectFault(0x5530, sink);
  EXPECT_EQ(sink.last.id, 0x083u);
  EXPECT_EQ(node.state(), State::kFault);
  node.onFrame(makeRpdo1(3, {controlword::kFaultReset, 0}), sink);
  EXPECT_EQ(node.state(), State::kSwitchOnDisabled);  // rising edge of bit 7
  node.onFrame(makeSync(), sink);
  EXPECT_EQ(sink.last.id, 0x183u);
}

}  // namespace
}  // namespace isc::sim
