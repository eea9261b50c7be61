#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "firmware/telemetry/telemetry_ring.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

/// Every field derived from one counter, so a torn record is detectable.
TelemetryRecord recordFor(std::uint64_t i) {
  TelemetryRecord r;
  r.tick = i;
  r.t = static_cast<double>(i) * 1e-3;
  r.u = static_cast<double>(i % 1000) / 1000.0;
  for (auto& x : r.q) x = static_cast<double>(i);
  r.grip[6] = static_cast<double>(i);
  r.vision_age_ms = static_cast<double>(i);
  return r;
}

bool consistent(const TelemetryRecord& r) {
  const double v = static_cast<double>(r.tick);
  for (const double x : r.q) {
    if (x != v) return false;
  }
  return r.grip[6] == v && r.vision_age_ms == v && r.t == v * 1e-3;
}

TEST(TelemetryCsv, HeaderHasTheContractColumnsInOrder) {
  const std::string h(telemetryCsvHeader());
  for (const char* col : {"t,u,lambda_1,lambda_2,lambda_3,lambda_u,f_1,f_2,f_3,H,H_JL,H_S,H_C,H_traj,q_1",
                          "qcmd_6,qc_1", "y_4,tau_1", "psibar_3,tank,grip_x", "grip_qz,fault,vision_age_ms"}) {
    EXPECT_NE(h.find(col), std::string::npos) << col;
  }
  // Issue #17's columns come last, after every older one: readers by position keep working
  // (§1's image columns, then §2's lambda_A ones).
  const std::string tail =
      "deadline_misses,missed_periods,img_g_x,img_g_y,img_o_x,img_o_y,img_mid_x,img_mid_y,img_spread,"
      "lambda_A_1,lambda_A_2,lambda_A_3,lambda_A_ang_1,lambda_A_ang_2,lambda_A_ang_3";
  EXPECT_EQ(h.substr(h.size() - std::min(h.size(), tail.size())), tail);
  char line[kTelemetryCsvLineMax];
  const std::size_t n = formatTelemetryCsv(recordFor(7), line, sizeof line);
  ASSERT_GT(n, 0u);
  // As many fields as header columns.
  EXPECT_EQ(std::count(line, line + n, ','), std::count(h.begin(), h.end(), ','));
  EXPECT_EQ(line[n - 1], '\n');
}

TEST(TelemetryCsv, FormattingIsDeterministicAndRoundTrips) {
  TelemetryRecord r = recordFor(3);
  r.f[0] = 0.1 + 0.2;
  r.H = -0.0;
  char a[kTelemetryCsvLineMax], b[kTelemetryCsvLineMax];
  const std::size_t na = formatTelemetryCsv(r, a, sizeof a);
  const std::size_t nb = formatTelemetryCsv(r, b, sizeof b);
  ASSERT_EQ(na, nb);
  EXPECT_EQ(std::memcmp(a, b, na), 0);
  EXPECT_NE(std::string(a).find("0.30000000000000004"), std::string::npos);
  EXPECT_EQ(std::string(a).find("-0,"), std::string::npos);
}

TEST(TelemetryCsv, TooSmallABufferIsAnErrorNotAnOverflow) {
  char small[16];
  EXPECT_EQ(formatTelemetryCsv(recordFor(1), small, sizeof small), 0u);
}

TEST(TelemetryRing, ReaderGetsEveryRecordInOrderWhenKeepingUp) {
  std::vector<unsigned char> memory(telemetryRingBytes(64));
  TelemetryWriter writer(memory.data(), 64);
  TelemetryReader reader;
  const char* why = nullptr;
  ASSERT_TRUE(reader.attach(memory.data(), memory.size(), &why)) << why;
  std::vector<TelemetryRecord> out(64);
  std::uint64_t expected = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    writer.push(recordFor(i));
    if (i % 10 == 9) {
      const std::size_t n = reader.drain(out.data(), out.size());
      for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(out[k].tick, expected++);
    }
  }
  EXPECT_EQ(expected, 1000u);
  EXPECT_EQ(reader.lost(), 0u);
}

TEST(TelemetryRing, ALappedReaderCountsTheLossAndResumes) {
  std::vector<unsigned char> memory(telemetryRingBytes(16));
  TelemetryWriter writer(memory.data(), 16);
  TelemetryReader reader;
  ASSERT_TRUE(reader.attach(memory.data(), memory.size(), nullptr));
  for (std::uint64_t i = 0; i < 100; ++i) writer.push(recordFor(i));
  std::vector<TelemetryRecord> out(100);
  const std::size_t n = reader.drain(out.data(), out.size());
  EXPECT_EQ(n, 16u);
  EXPECT_EQ(out[0].tick, 84u);
  EXPECT_EQ(reader.lost(), 84u);
}

TEST(TelemetryRing, BlackBoxSnapshotHoldsTheLastCapacityTicks) {
  std::vector<unsigned char> memory(telemetryRingBytes(32));
  TelemetryWriter writer(memory.data(), 32);
  for (std::uint64_t i = 0; i < 50; ++i) writer.push(recordFor(i));
  writer.markSafetyStop(49);
  TelemetryReader reader;
  ASSERT_TRUE(reader.attach(memory.data(), memory.size(), nullptr));
  std::vector<TelemetryRecord> box(32);
  ASSERT_EQ(reader.snapshot(box.data(), box.size()), 32u);
  EXPECT_EQ(box.front().tick, 18u);
  EXPECT_EQ(box.back().tick, 49u);
  EXPECT_EQ(reader.safetyStops(), 1u);
  EXPECT_EQ(reader.safetyStopTick(), 49u);
}

TEST(TelemetryRing, RejectsForeignMemory) {
  std::vector<unsigned char> memory(4096, 0xAB);
  TelemetryReader reader;
  const char* why = nullptr;
  EXPECT_FALSE(reader.attach(memory.data(), memory.size(), &why));
  EXPECT_NE(std::string(why).find("magic"), std::string::npos);
}

TEST(TelemetryRing, PushDoesNotAllocate) {
  std::vector<unsigned char> memory(telemetryRingBytes(8));
  TelemetryWriter writer(memory.data(), 8);
  const TelemetryRecord r = recordFor(1);
  test::NoAllocGuard guard;
  for (int i = 0; i < 100; ++i) writer.push(r);
  EXPECT_EQ(guard.allocations(), 0u);
}

TEST(TelemetryRing, ConcurrentWriterProcessNeverYieldsATornRecord) {
  constexpr std::uint32_t kCapacity = 64;
  // Memory shared with the forked writer, as a shm segment would be (drivers/common has those).
  const std::size_t bytes = telemetryRingBytes(kCapacity);
  void* shared = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(shared, MAP_FAILED);
  TelemetryWriter writer(shared, kCapacity);
  constexpr std::uint64_t kRecords = 400000;
  int go[2];
  ASSERT_EQ(pipe(go), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    char c = 0;
    if (read(go[0], &c, 1) != 1) _exit(1);  // start once the reader is attached
    for (std::uint64_t i = 0; i < kRecords; ++i) writer.push(recordFor(i));
    writer.markStopped();
    _exit(0);
  }
  TelemetryReader reader;
  ASSERT_TRUE(reader.attach(shared, bytes, nullptr));
  ASSERT_EQ(write(go[1], "g", 1), 1);
  std::vector<TelemetryRecord> out(kCapacity);
  std::uint64_t received = 0, torn = 0, last = 0;
  bool first = true, ordered = true;
  auto drainOnce = [&] {
    const std::size_t n = reader.drain(out.data(), out.size());
    for (std::size_t k = 0; k < n; ++k) {
      torn += consistent(out[k]) ? 0 : 1;
      ordered = ordered && (first || out[k].tick > last);
      last = out[k].tick;
      first = false;
    }
    received += n;
    return n;
  };
  while (reader.writerAlive()) drainOnce();
  while (drainOnce() > 0) {
  }
  int status = 0;
  waitpid(child, &status, 0);
  munmap(shared, bytes);
  EXPECT_EQ(torn, 0u);
  EXPECT_TRUE(ordered);
  EXPECT_EQ(received + reader.lost(), kRecords) << "written " << reader.written() << " received " << received << " lost " << reader.lost();
  EXPECT_GT(received, 0u);
  close(go[0]);
  close(go[1]);
}

}  // namespace
}  // namespace isc
