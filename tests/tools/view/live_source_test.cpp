// GIVEN a telemetry ring in shared memory, WHEN isc-view follows it live, THEN the rows arrive
// as the CSV would hold them, the newest row is always there, and a firmware that stops and
// starts again (the segment re-created under the same name) is reported and followed again.
#include "tools/view/live_source.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "drivers/common/shared_memory.hpp"
#include "firmware/config/system_config.hpp"

namespace isc::view {
namespace {

using namespace std::chrono_literals;

struct FakeFirmware {
  drivers::SharedMemorySegment segment;
  TelemetryWriter writer;
  explicit FakeFirmware(const std::string& name) {
    segment = drivers::SharedMemorySegment::create(name, telemetryRingBytes(256), 0600);
    writer = TelemetryWriter(segment.data(), 256);
  }
  void push(std::uint64_t tick) {
    TelemetryRecord r;
    r.tick = tick;
    r.t = 0.001 * static_cast<double>(tick);
    r.q = {0.1, -1.2, 2.6, 0.0, 1.2, static_cast<double>(tick)};
    writer.push(r);
  }
};

template <typename Predicate>
bool eventually(Predicate p) {
  for (int i = 0; i < 300; ++i) {
    if (p()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

TEST(LiveSource, FollowsTheRingAndSurvivesARestart) {
  const std::string name = "/isc-view-test-" + std::to_string(::getpid());
  LiveOptions options;
  options.ring = name;
  options.historyEvery = 2;
  LiveSource live(options, defaultSystemConfig());
  EXPECT_TRUE(eventually([&] { return live.status()["state"] == "waiting"; }));
  {
    FakeFirmware fw(name);
    for (std::uint64_t k = 0; k < 100; ++k) fw.push(k);
    std::uint64_t sequence = 0;
    ASSERT_TRUE(eventually([&] { return live.latest(sequence) && live.latest(sequence)->value(0, "q_6") == 99.0; }));
    EXPECT_EQ(live.status()["state"], "following");
    ASSERT_TRUE(eventually([&] { return live.rows()->rows() == 50; }));  // every 2nd tick
    const auto rows = live.rows();
    EXPECT_EQ(rows->columns().front(), "t");
    EXPECT_DOUBLE_EQ(rows->value(49, "q_6"), 98.0);
    EXPECT_DOUBLE_EQ(rows->value(49, "t"), 0.098);
    fw.writer.markStopped();
    EXPECT_TRUE(eventually([&] { return live.status()["state"] == "stopped"; }));
    fw.segment.unlink();
  }
  EXPECT_TRUE(eventually([&] { return live.status()["state"] == "waiting"; }));
  FakeFirmware again(name);
  for (std::uint64_t k = 0; k < 10; ++k) again.push(k);
  std::uint64_t sequence = 0;
  ASSERT_TRUE(eventually([&] {
    const auto latest = live.latest(sequence);
    return latest && latest->value(0, "q_6") == 9.0 && live.status()["attaches"] == 2;
  }));
  // The new run's history alone (its time starts again), and the restart among the events.
  ASSERT_TRUE(eventually([&] { return live.rows()->rows() == 5; }));
  bool reattached = false;
  for (const Json& e : live.events()) reattached = reattached || e["kind"] == "reattached";
  EXPECT_TRUE(reattached);
  again.segment.unlink();
}

}  // namespace
}  // namespace isc::view
