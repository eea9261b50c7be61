// The shared-memory vision record: writer C API → reader, validation, a dead writer,
// and a concurrent writer hammering the record while the reader checks that no torn
// record is ever accepted.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <stdexcept>
#include <string>
#include <thread>

#include "drivers/vision_shm/isc_vision_writer.h"
#include "drivers/vision_shm/vision_shm_reader.hpp"
#include "drivers/vision_shm/vision_shm_record.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc::drivers {
namespace {

namespace vs = vision_shm;

std::string uniqueName(const char* test) {
  return "/isc_test_" + std::string(test) + "_" + std::to_string(::getpid());
}

/// The writer handle, closed (and the segment removed) at the end of the test.
struct Writer {
  explicit Writer(const std::string& n, unsigned mode = 0640) : name(n) {
    ::shm_unlink(name.c_str());
    w = isc_vision_writer_open(name.c_str(), mode, err, sizeof(err));
  }
  ~Writer() {
    if (w != nullptr) isc_vision_writer_close(w, 1);
    ::shm_unlink(name.c_str());
  }
  std::string name;
  isc_vision_writer* w = nullptr;
  char err[256] = {};
};

/// A read-write mapping of the record for tests that play a misbehaving writer.
struct RawRecord {
  explicit RawRecord(const std::string& name) {
    const int fd = ::shm_open(name.c_str(), O_RDWR, 0);
    p = static_cast<vs::Record*>(::mmap(nullptr, sizeof(vs::Record), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0));
    ::close(fd);
  }
  ~RawRecord() { ::munmap(p, sizeof(vs::Record)); }
  vs::Record* p;
};

isc_vision_pose pose(double x, double angle) {
  isc_vision_pose p{{x, 2 * x, 0.5}, {std::cos(0.5 * angle), 0.0, 0.0, std::sin(0.5 * angle)}};
  return p;
}

TEST(VisionShm, PublishedPosesReachTheReaderOnce) {
  Writer writer(uniqueName("roundtrip"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  VisionShmReader reader({writer.name, 16, 1e-6});
  EXPECT_EQ(reader.latest().status, hal::VisionReadStatus::kNoSample);

  const isc_vision_pose cMo = pose(0.1, 0.3);
  const isc_vision_pose cMg = pose(-0.2, -0.1);
  ASSERT_EQ(isc_vision_writer_publish(writer.w, &cMo, ISC_VISION_OK, &cMg, ISC_VISION_DEGRADED, 12.5), 0);
  const hal::VisionReading r = reader.latest();
  ASSERT_EQ(r.status, hal::VisionReadStatus::kNewSample);
  EXPECT_EQ(r.sample.sequence, 1u);
  EXPECT_DOUBLE_EQ(r.sample.captureTime, 12.5);
  EXPECT_DOUBLE_EQ(r.sample.cTo.p.y(), 0.2);
  EXPECT_NEAR(r.sample.cTo.R(1, 0), std::sin(0.3), 1e-12);
  EXPECT_NEAR(r.sample.cTg.R(0, 1), std::sin(0.1), 1e-12);
  EXPECT_EQ(r.sample.cToQuality, hal::PoseQuality::kOk);
  EXPECT_EQ(r.sample.cTgQuality, hal::PoseQuality::kDegraded);
  EXPECT_EQ(reader.latest().status, hal::VisionReadStatus::kNoNewSample);
  EXPECT_EQ(reader.latest().sample.sequence, 1u);
}

TEST(VisionShm, WriterRefusesBadArguments) {
  Writer writer(uniqueName("args"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  isc_vision_pose cMo = pose(0.1, 0.3);
  const isc_vision_pose cMg = pose(0.1, 0.3);
  cMo.q[0] *= 1.01;
  EXPECT_EQ(isc_vision_writer_publish(writer.w, &cMo, 0, &cMg, 0, 1.0), -1);
  cMo = pose(NAN, 0.0);
  EXPECT_EQ(isc_vision_writer_publish(writer.w, &cMo, 0, &cMg, 0, 1.0), -1);
  cMo = pose(0.0, 0.0);
  EXPECT_EQ(isc_vision_writer_publish(writer.w, &cMo, 3, &cMg, 0, 1.0), -1);
  EXPECT_EQ(isc_vision_writer_publish(writer.w, &cMo, 0, nullptr, 0, 1.0), -1);
  EXPECT_EQ(isc_vision_writer_sequence(writer.w), 0u);
}

TEST(VisionShm, PermissionsComeFromTheParameterAndWorldWritableIsRefused) {
  Writer world(uniqueName("perm_world"), 0666);
  EXPECT_EQ(world.w, nullptr);
  EXPECT_NE(std::string(world.err).find("world-writable"), std::string::npos) << world.err;

  Writer writer(uniqueName("perm"), 0640);
  ASSERT_NE(writer.w, nullptr) << writer.err;
  const int fd = ::shm_open(writer.name.c_str(), O_RDONLY, 0);
  struct stat st {};
  ASSERT_EQ(::fstat(fd, &st), 0);
  ::close(fd);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  ::fchmod(::shm_open(writer.name.c_str(), O_RDWR, 0), 0646);  // someone loosened it
  EXPECT_THROW(VisionShmReader({writer.name, 16, 1e-6}), std::runtime_error);
}

TEST(VisionShm, MissingSegmentFailsAtStartUpNamingIt) {
  try {
    VisionShmReader reader({"/isc_test_does_not_exist", 16, 1e-6});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/isc_test_does_not_exist"), std::string::npos) << e.what();
  }
}

TEST(VisionShm, InvalidRecordsAreRejectedAndCounted) {
  Writer writer(uniqueName("invalid"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  VisionShmReader reader({writer.name, 16, 1e-6});
  RawRecord raw(writer.name);

  vs::Values v;
  v.cTo.p = {0.1, 0.2, 0.3};
  v.cToQuality = v.cTgQuality = 0;
  v.sequence = 1;
  v.captureTime = 1.0;
  vs::Words words{};

  v.cTo.q = {0.9, 0.0, 0.0, 0.0};  // not unit
  vs::pack(v, words);
  vs::writeRecord(*raw.p, words);
  EXPECT_EQ(reader.latest().status, hal::VisionReadStatus::kInvalid);
  EXPECT_EQ(reader.counters().notUnitQuaternion, 1u);

  v.cTo.q = {1.0, 0.0, 0.0, 0.0};
  v.sequence = 2;
  v.cTg.p[1] = INFINITY;
  vs::pack(v, words);
  vs::writeRecord(*raw.p, words);
  EXPECT_EQ(reader.latest().status, hal::VisionReadStatus::kInvalid);
  EXPECT_EQ(reader.counters().nonFinite, 1u);

  v.cTg.p[1] = 0.0;
  v.sequence = 3;
  v.cTgQuality = 7;
  vs::pack(v, words);
  vs::writeRecord(*raw.p, words);
  EXPECT_EQ(reader.latest().status, hal::VisionReadStatus::kInvalid);
  EXPECT_EQ(reader.counters().badQuality, 1u);

  v.cTgQuality = 0;
  v.sequence = 4;
  vs::pack(v, words);
  words[vs::kCtoP + 2] ^= 1u;  // one bit of a translation flipped after the checksum
  vs::writeRecord(*raw.p, words);
  EXPECT_EQ(reader.latest().status, hal::VisionReadStatus::kInvalid);
  EXPECT_EQ(reader.counters().badChecksum, 1u);

  raw.p->header.store(vs::kHeaderWord + (1ull << 32), std::memory_order_relaxed);  // version 2
  EXPECT_EQ(reader.latest().status, hal::VisionReadStatus::kInvalid);
  EXPECT_EQ(reader.counters().badHeader, 1u);
  EXPECT_EQ(reader.counters().newSamples, 0u);
}

// The writer creates and sizes the segment before it stamps the header: a reader that maps
// it in between sees zero pages. That is "nothing yet" (the CI once saw it as invalid);
// a header zeroed after samples were read is not.
TEST(VisionShm, GivenASegmentNotYetStampedWhenReadThenNoSampleAndAfterSamplesAZeroHeaderIsInvalid) {
  Writer writer(uniqueName("unstamped"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  VisionShmReader reader({writer.name, 16, 1e-6});
  RawRecord raw(writer.name);
  raw.p->header.store(0, std::memory_order_relaxed);  // as between ftruncate and the first store
  EXPECT_EQ(reader.latest().status, hal::VisionReadStatus::kNoSample);
  EXPECT_EQ(reader.counters().notYetWritten, 1u);
  EXPECT_EQ(reader.counters().badHeader, 0u);

  raw.p->header.store(vs::kHeaderWord, std::memory_order_relaxed);
  vs::Values v;
  v.cTo.p = {0.1, 0.2, 0.3};
  v.sequence = 1;
  v.captureTime = 1.0;
  vs::Words words{};
  vs::pack(v, words);
  vs::writeRecord(*raw.p, words);
  ASSERT_EQ(reader.latest().status, hal::VisionReadStatus::kNewSample);

  raw.p->header.store(0, std::memory_order_relaxed);
  EXPECT_EQ(reader.latest().status, hal::VisionReadStatus::kInvalid);
  EXPECT_EQ(reader.counters().badHeader, 1u);
  EXPECT_EQ(reader.counters().notYetWritten, 1u);
}

TEST(VisionShm, TornCopyFailsTheChecksum) {
  vs::Values a;
  a.cTo.p = {1, 1, 1};
  a.sequence = 1;
  vs::Values b = a;
  b.cTo.p = {2, 2, 2};
  b.sequence = 2;
  vs::Words wa{}, wb{};
  vs::pack(a, wa);
  vs::pack(b, wb);
  vs::Words torn = wa;
  for (std::size_t i = 0; i < vs::kPayloadWords / 2; ++i) torn[i] = wb[i];
  vs::Values out;
  EXPECT_EQ(vs::unpack(torn, 1e-6, out), vs::Validation::kBadChecksum);
  EXPECT_EQ(vs::unpack(wb, 1e-6, out), vs::Validation::kOk);
}

TEST(VisionShm, WriterDeadMidWriteDoesNotBlockTheReader) {
  Writer writer(uniqueName("dead"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  const isc_vision_pose p = pose(0.1, 0.2);
  ASSERT_EQ(isc_vision_writer_publish(writer.w, &p, 0, &p, 0, 1.0), 0);
  VisionShmReader reader({writer.name, 8, 1e-6});
  ASSERT_EQ(reader.latest().status, hal::VisionReadStatus::kNewSample);
  {
    RawRecord raw(writer.name);
    raw.p->seqlock.fetch_add(1);  // odd, and nobody will ever finish the write
  }
  const auto t0 = std::chrono::steady_clock::now();
  const hal::VisionReading r = reader.latest();
  const auto elapsed = std::chrono::steady_clock::now() - t0;
  EXPECT_EQ(r.status, hal::VisionReadStatus::kInconsistent);
  EXPECT_EQ(r.sample.sequence, 1u);  // the last good sample is still there to age out
  EXPECT_EQ(reader.counters().busy, 1u);
  EXPECT_EQ(reader.counters().retries, 7u);
  EXPECT_LT(elapsed, std::chrono::milliseconds(5));

  // A restarted writer repairs the record and continues the sequence.
  isc_vision_writer* again = isc_vision_writer_open(writer.name.c_str(), 0640, nullptr, 0);
  ASSERT_NE(again, nullptr);
  ASSERT_EQ(isc_vision_writer_publish(again, &p, 0, &p, 0, 2.0), 0);
  const hal::VisionReading after = reader.latest();
  EXPECT_EQ(after.status, hal::VisionReadStatus::kNewSample);
  EXPECT_EQ(after.sample.sequence, 2u);
  isc_vision_writer_close(again, 0);
}

/// Every field of sample n is a function of n: a mixed record cannot pass the check.
isc_vision_pose derived(std::uint64_t n, double sign) {
  const double a = 1e-3 * static_cast<double>(n % 100000);
  return {{sign * static_cast<double>(n), 2.0 * static_cast<double>(n), -static_cast<double>(n)},
          {std::cos(0.5 * a), 0.0, std::sin(0.5 * a), 0.0}};
}

bool consistent(const hal::VisionSample& s) {
  const auto n = static_cast<double>(s.sequence);
  const double a = 1e-3 * static_cast<double>(s.sequence % 100000);
  const Pose o{Quat(std::cos(0.5 * a), 0.0, std::sin(0.5 * a), 0.0).toRotationMatrix(), Vec3(n, 2 * n, -n)};
  return s.cTo.p == o.p && s.cTg.p == Vec3(-n, 2 * n, -n) && (s.cTo.R - o.R).cwiseAbs().maxCoeff() < 1e-12 &&
         (s.cTg.R - o.R).cwiseAbs().maxCoeff() < 1e-12 && s.captureTime == 1e-3 * n;
}

TEST(VisionShm, ConcurrentWriterNeverYieldsATornSample) {
  Writer writer(uniqueName("concurrent"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  VisionShmReader reader({writer.name, 64, 1e-6});
  std::atomic<bool> stop{false};
  std::thread producer([&] {
    for (std::uint64_t n = 1; !stop.load(std::memory_order_relaxed); ++n) {
      const isc_vision_pose o = derived(n, 1.0);
      const isc_vision_pose g = derived(n, -1.0);
      isc_vision_writer_publish(writer.w, &o, 0, &g, 1, 1e-3 * static_cast<double>(n));
    }
  });
  int fresh = 0;
  int torn = 0;
  int busy = 0;
  std::uint64_t last = 0;
  int reads = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  // 2 million reads and 20000 fresh samples, or 3 s on a loaded host (where the two
  // threads share a CPU and overlap only at preemptions).
  for (; (reads < 2000000 || fresh < 20000) && std::chrono::steady_clock::now() < deadline; ++reads) {
    const hal::VisionReading r = reader.latest();
    if (r.status == hal::VisionReadStatus::kNewSample) {
      ++fresh;
      if (!consistent(r.sample) || r.sample.sequence <= last) ++torn;
      last = r.sample.sequence;
    } else if (r.status == hal::VisionReadStatus::kInconsistent) {
      ++busy;
    }
  }
  stop = true;
  producer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_GE(fresh, 20);
  EXPECT_EQ(reader.counters().badChecksum, 0u);  // the seqlock alone caught every overlap
  std::printf("[ info     ] %d new samples, %d busy reads, %llu retries in %d reads\n", fresh, busy,
              static_cast<unsigned long long>(reader.counters().retries), reads);
  std::printf("[ info     ] checksum %llu nonfinite %llu unit %llu quality %llu header %llu seq %llu\n",
              static_cast<unsigned long long>(reader.counters().badChecksum),
              static_cast<unsigned long long>(reader.counters().nonFinite),
              static_cast<unsigned long long>(reader.counters().notUnitQuaternion),
              static_cast<unsigned long long>(reader.counters().badQuality),
              static_cast<unsigned long long>(reader.counters().badHeader), static_cast<unsigned long long>(last));
}

TEST(VisionShm, ForkedWriterProcessIsReadConsistently) {
  Writer writer(uniqueName("fork"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  VisionShmReader reader({writer.name, 64, 1e-6});
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    isc_vision_writer* w = isc_vision_writer_open(writer.name.c_str(), 0640, nullptr, 0);
    for (std::uint64_t n = 1; n <= 200000 && w != nullptr; ++n) {
      const isc_vision_pose o = derived(n, 1.0);
      const isc_vision_pose g = derived(n, -1.0);
      isc_vision_writer_publish(w, &o, 0, &g, 0, 1e-3 * static_cast<double>(n));
    }
    ::_exit(w != nullptr ? 0 : 1);
  }
  int fresh = 0;
  int torn = 0;
  int status = 0;
  bool exited = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (int k = 0; !exited && std::chrono::steady_clock::now() < deadline; ++k) {
    const hal::VisionReading r = reader.latest();
    if (r.status == hal::VisionReadStatus::kNewSample) {
      ++fresh;
      torn += consistent(r.sample) ? 0 : 1;
    }
    if ((k & 1023) == 0) {
      exited = ::waitpid(child, &status, WNOHANG) == child;
      std::this_thread::yield();
    }
  }
  if (!exited) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(torn, 0);
  EXPECT_GT(fresh, 0);
}

TEST(VisionShm, LatestDoesNotAllocate) {
  Writer writer(uniqueName("alloc"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  VisionShmReader reader({writer.name, 16, 1e-6});
  const isc_vision_pose p = pose(0.1, 0.2);
  test::NoAllocGuard guard;
  for (int k = 0; k < 1000; ++k) {
    isc_vision_writer_publish(writer.w, &p, 0, &p, 0, 1e-3 * k);
    const hal::VisionReading r = reader.latest();
    EXPECT_EQ(r.status, hal::VisionReadStatus::kNewSample);
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

isc_vision_pose poseAt(double z) {
  isc_vision_pose p{};
  p.p[2] = z;
  p.q[0] = 1.0;
  return p;
}

TEST(VisionShm, OnlyTheConfiguredWritersSegmentIsRead) {
  Writer writer(uniqueName("owner"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  VisionShmReaderConfig config;
  config.name = writer.name;
  config.writer = {::getuid(), ::getgid()};
  EXPECT_NO_THROW(VisionShmReader{config});
  config.writer = {::getuid() + 1000, static_cast<gid_t>(-1)};  // a pre-created segment of someone else
  try {
    VisionShmReader reader(config);
    ADD_FAILURE() << "read a segment of another user";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("owned by uid"), std::string::npos) << e.what();
  }
  config.writer = {static_cast<uid_t>(-1), ::getgid() + 1000};
  EXPECT_THROW(VisionShmReader{config}, std::runtime_error);
}

TEST(VisionShm, TheWriterGivesTheSegmentTheGroupItIsAsked) {
  const std::string name = uniqueName("group");
  ::shm_unlink(name.c_str());
  char err[256] = {};
  const std::string gid = std::to_string(::getgid());
  isc_vision_writer* w = isc_vision_writer_open_group(name.c_str(), 0640, gid.c_str(), err, sizeof err);
  ASSERT_NE(w, nullptr) << err;
  struct stat st {};
  const int fd = ::shm_open(name.c_str(), O_RDONLY, 0);
  ASSERT_EQ(::fstat(fd, &st), 0);
  ::close(fd);
  EXPECT_EQ(st.st_gid, ::getgid());
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  isc_vision_writer_close(w, 1);
  EXPECT_EQ(isc_vision_writer_open_group(name.c_str(), 0640, "no-such-group-isc", err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("no such group"), std::string::npos) << err;
  ::shm_unlink(name.c_str());
}

/// GIVEN a reader mapping the segment WHEN another process truncates it THEN latest() reads
/// no garbage and does not die (SIGBUS), it says the segment cannot be trusted; once the
/// writer re-creates the segment, maintain() (outside the loop) re-opens it, checking its
/// owner again, and samples flow. In a child process: a SIGBUS fails the test only.
TEST(VisionShm, ATruncatedSegmentIsSurvivedAndReopenedWhenTheWriterRecreatesIt) {
  const std::string name = uniqueName("truncate");
  ::shm_unlink(name.c_str());
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    char err[256] = {};
    isc_vision_writer* w = isc_vision_writer_open(name.c_str(), 0640, err, sizeof err);
    if (w == nullptr) _exit(2);
    VisionShmReaderConfig config;
    config.name = name;
    config.writer = {::getuid(), ::getgid()};
    VisionShmReader reader(config);
    const isc_vision_pose o = poseAt(0.6), g = poseAt(0.4);
    if (isc_vision_writer_publish(w, &o, ISC_VISION_OK, &g, ISC_VISION_OK, 1.0) != 0) _exit(3);
    if (reader.latest().status != hal::VisionReadStatus::kNewSample) _exit(4);
    const int fd = ::shm_open(name.c_str(), O_RDWR, 0);
    if (fd < 0 || ::ftruncate(fd, 0) != 0) _exit(5);
    ::close(fd);
    if (reader.latest().status != hal::VisionReadStatus::kUntrusted) _exit(6);  // would be SIGBUS
    if (reader.maintain().find("empty") == std::string::npos) _exit(7);  // still truncated: said, nothing handed over
    if (reader.latest().status != hal::VisionReadStatus::kUntrusted) _exit(8);
    // The writer starts again: a new segment under the same name.
    isc_vision_writer_close(w, 1);
    w = isc_vision_writer_open(name.c_str(), 0640, err, sizeof err);
    if (w == nullptr) _exit(9);
    const isc_vision_pose o2 = poseAt(0.7);
    if (isc_vision_writer_publish(w, &o2, ISC_VISION_OK, &g, ISC_VISION_OK, 2.0) != 0) _exit(10);
    if (!reader.maintain().empty()) _exit(11);
    const hal::VisionReading r = reader.latest();
    if (r.status != hal::VisionReadStatus::kNewSample || std::fabs(r.sample.cTo.p.z() - 0.7) > 1e-12) _exit(12);
    if (reader.counters().reopens != 1 || reader.counters().truncated < 2) _exit(13);
    reader.maintain();  // releases the old mapping
    isc_vision_writer_close(w, 1);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ::shm_unlink(name.c_str());
}

TEST(VisionShm, AReopenIsRefusedWhenTheNewSegmentIsNotTheWritersAnyMore) {
  const std::string name = uniqueName("reopen_owner");
  Writer writer(name);
  ASSERT_NE(writer.w, nullptr) << writer.err;
  VisionShmReaderConfig config;
  config.name = name;
  config.writer = {::getuid(), ::getgid()};
  VisionShmReader reader(config);
  // Someone re-creates the name with a segment of another group: refused on re-open.
  ::shm_unlink(name.c_str());
  const int fd = ::shm_open(name.c_str(), O_CREAT | O_RDWR, 0640);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, sizeof(vs::Record)), 0);
  if (::getuid() == 0) {
    ASSERT_EQ(::fchown(fd, static_cast<uid_t>(-1), ::getgid() + 1), 0);
    const std::string why = reader.maintain();
    EXPECT_NE(why.find("group"), std::string::npos) << why;
    EXPECT_EQ(reader.counters().reopens, 0u);
  }
  ::close(fd);
}

}  // namespace
}  // namespace isc::drivers
