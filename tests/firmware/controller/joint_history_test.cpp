// The joints of the last ticks (firmware/controller/joint_history.hpp): the entry of the tick
// at or before a capture time, the newest for a time ahead, the oldest (counted) for one older
// than the history.
#include "firmware/controller/joint_history.hpp"

#include <gtest/gtest.h>

namespace isc {
namespace {

TEST(JointHistory, GivenACaptureTimeThenTheJointsOfTheTickAtOrBeforeItAreGiven) {
  JointHistory h;
  for (int k = 0; k < 100; ++k) h.push(k * 0.001, JointVector::Constant(k));
  EXPECT_EQ(h.at(0.0505)[0], 50.0);
  EXPECT_EQ(h.at(0.050)[0], 50.0);
  EXPECT_EQ(h.at(1.0)[0], 99.0);  // ahead of every tick: the newest
  EXPECT_EQ(h.older(), 0u);
  EXPECT_EQ(h.at(-1.0)[0], 0.0);  // older than the history: the oldest, counted
  EXPECT_EQ(h.older(), 1u);
}

TEST(JointHistory, GivenMoreTicksThanItHoldsThenTheOldestAreForgotten) {
  JointHistory h;
  const int n = static_cast<int>(JointHistory::kCapacity) + 10;
  for (int k = 0; k < n; ++k) h.push(k * 0.001, JointVector::Constant(k));
  EXPECT_EQ(h.at(0.005)[0], 10.0);  // ticks 0-9 are gone: the oldest kept is tick 10
  EXPECT_EQ(h.older(), 1u);
  EXPECT_EQ(h.at((n - 1) * 0.001)[0], n - 1.0);
}

}  // namespace
}  // namespace isc
