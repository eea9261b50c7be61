// The in-process CAN bus the tests and the simulated cell put simulated nodes on.
#include "drivers/sim/inprocess_can_transport.hpp"

#include <gtest/gtest.h>

#include <array>

namespace isc::sim {
namespace {

namespace cia402 = drivers::cia402;
using drivers::CanFrame;
using drivers::CanIo;

TEST(InProcessCanTransport, AFullReceiveQueueDropsAndCounts) {
  std::array<Cia402SimNodeParams, 1> one{};
  one[0].nodeId = 1;
  InProcessCanTransport bus{one};
  ASSERT_EQ(bus.send(cia402::makeNmt(cia402::kNmtStart, 1)), CanIo::kOk);
  for (int k = 0; k < 300; ++k) bus.send(cia402::makeSync());  // one TPDO each, nobody reading
  EXPECT_EQ(bus.droppedFrames(), 300u - InProcessCanTransport::kQueueCapacity);
  CanFrame f;
  std::size_t n = 0;
  while (bus.receive(f) == CanIo::kOk) ++n;
  EXPECT_EQ(n, InProcessCanTransport::kQueueCapacity);
}

}  // namespace
}  // namespace isc::sim
