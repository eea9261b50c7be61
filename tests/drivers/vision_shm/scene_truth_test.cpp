// The scene-truth record a simulated cell publishes for the ViSP tracker's `sim:` source:
// writer C API → reader, validation (checksum, non-finite, quaternions, presence bits,
// another layout), the owner checks, a truncation survived and a re-created segment
// re-opened, and a C client of the writer.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "drivers/vision_shm/isc_scene_truth.h"
#include "drivers/vision_shm/scene_truth_reader.hpp"
#include "drivers/vision_shm/scene_truth_record.hpp"
#include "drivers/vision_shm/vision_shm_record.hpp"

namespace isc::drivers {
namespace {

namespace st = scene_truth;

std::string uniqueName(const char* test) { return "/isc_test_truth_" + std::string(test) + "_" + std::to_string(::getpid()); }

struct Writer {
  explicit Writer(const std::string& n, unsigned mode = 0640, const char* group = nullptr) : name(n) {
    ::shm_unlink(name.c_str());
    w = isc_scene_truth_writer_open(name.c_str(), mode, group, err, sizeof(err));
  }
  ~Writer() {
    if (w != nullptr) isc_scene_truth_writer_close(w, 1);
    ::shm_unlink(name.c_str());
  }
  std::string name;
  isc_scene_truth_writer* w = nullptr;
  char err[256] = {};
};

/// A read-write mapping of the record for tests that play a misbehaving writer.
struct RawRecord {
  explicit RawRecord(const std::string& name) {
    const int fd = ::shm_open(name.c_str(), O_RDWR, 0);
    p = static_cast<st::Record*>(::mmap(nullptr, sizeof(st::Record), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0));
    ::close(fd);
  }
  ~RawRecord() { ::munmap(p, sizeof(st::Record)); }
  st::Record* p;
};

isc_vision_pose pose(double depth, double angle) {
  return isc_vision_pose{{0.01, -0.02, depth}, {std::cos(0.5 * angle), std::sin(0.5 * angle), 0.0, 0.0}};
}

SceneTruthReaderConfig configFor(const std::string& name) {
  SceneTruthReaderConfig c;
  c.name = name;
  c.writer = {::getuid(), ::getgid()};
  return c;
}

TEST(SceneTruth, GivenAPublishedTruthWhenReadThenTheSameValuesArriveOnce) {
  Writer writer(uniqueName("roundtrip"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  SceneTruthReader reader(configFor(writer.name));
  EXPECT_EQ(reader.latest().status, SceneTruthStatus::kNoSample);

  const isc_vision_pose cMo = pose(0.9, 0.4), cMg = pose(0.7, -2.0);
  ASSERT_EQ(isc_scene_truth_publish(writer.w, &cMo, &cMg, ISC_SCENE_OBJECT, 42.25), 0);
  const SceneTruthReading r = reader.latest();
  ASSERT_EQ(r.status, SceneTruthStatus::kNewSample);
  EXPECT_EQ(r.truth.sequence, 1u);
  EXPECT_EQ(r.truth.sceneTime, 42.25);
  EXPECT_EQ(r.truth.cTo.p[2], 0.9);
  EXPECT_EQ(r.truth.cTg.q[1], std::sin(-1.0));
  EXPECT_TRUE(r.truth.objectPresent);
  EXPECT_FALSE(r.truth.gripperPresent);
  EXPECT_EQ(reader.latest().status, SceneTruthStatus::kNoNewSample);
  ASSERT_EQ(isc_scene_truth_publish(writer.w, &cMo, &cMg, ISC_SCENE_OBJECT | ISC_SCENE_GRIPPER, 42.5), 0);
  EXPECT_EQ(reader.latest().truth.sequence, 2u);
  EXPECT_EQ(isc_scene_truth_sequence(writer.w), 2u);
}

TEST(SceneTruth, GivenBadArgumentsWhenPublishingThenNothingIsPublished) {
  Writer writer(uniqueName("args"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  isc_vision_pose cMo = pose(0.9, 0.4);
  const isc_vision_pose cMg = pose(0.7, 0.0);
  EXPECT_EQ(isc_scene_truth_publish(writer.w, &cMo, &cMg, 4u, 1.0), -1);  // unknown presence bit
  EXPECT_EQ(isc_scene_truth_publish(writer.w, &cMo, &cMg, 3u, NAN), -1);
  EXPECT_EQ(isc_scene_truth_publish(writer.w, nullptr, &cMg, 3u, 1.0), -1);
  cMo.q[0] *= 1.01;
  EXPECT_EQ(isc_scene_truth_publish(writer.w, &cMo, &cMg, 3u, 1.0), -1);
  cMo = pose(INFINITY, 0.0);
  EXPECT_EQ(isc_scene_truth_publish(writer.w, &cMo, &cMg, 3u, 1.0), -1);
  EXPECT_EQ(isc_scene_truth_sequence(writer.w), 0u);
  Writer world(uniqueName("world"), 0666);
  EXPECT_EQ(world.w, nullptr);
  EXPECT_NE(std::string(world.err).find("world-writable"), std::string::npos) << world.err;
  Writer noGroup(uniqueName("nogroup"), 0640, "no-such-group-isc");
  EXPECT_EQ(noGroup.w, nullptr);
  EXPECT_NE(std::string(noGroup.err).find("no such group"), std::string::npos) << noGroup.err;
}

TEST(SceneTruth, GivenACorruptRecordWhenReadThenItIsRejectedCountedAndTheLastGoodOneKept) {
  Writer writer(uniqueName("invalid"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  const isc_vision_pose cMo = pose(0.9, 0.4), cMg = pose(0.7, 0.1);
  ASSERT_EQ(isc_scene_truth_publish(writer.w, &cMo, &cMg, 3u, 1.0), 0);
  SceneTruthReader reader(configFor(writer.name));
  ASSERT_EQ(reader.latest().status, SceneTruthStatus::kNewSample);
  RawRecord raw(writer.name);

  st::Values v;
  v.cTo.p = {0.1, 0.2, 0.8};
  v.sceneTime = 2.0;
  st::Words words{};
  auto publishRaw = [&](std::uint64_t sequence) {
    v.sequence = sequence;
    st::pack(v, words);
  };

  publishRaw(2);
  words[st::kCtoP + 1] ^= 1u;  // one bit of a translation flipped after the checksum
  seqlockWrite(*raw.p, words);
  SceneTruthReading r = reader.latest();
  EXPECT_EQ(r.status, SceneTruthStatus::kInvalid);
  EXPECT_EQ(r.truth.sequence, 1u);  // the previous good sample stays
  EXPECT_EQ(reader.counters().badChecksum, 1u);

  v.cTg.p[0] = NAN;
  publishRaw(3);
  seqlockWrite(*raw.p, words);
  EXPECT_EQ(reader.latest().status, SceneTruthStatus::kInvalid);
  EXPECT_EQ(reader.counters().nonFinite, 1u);

  v.cTg.p[0] = 0.0;
  v.cTg.q = {0.5, 0.0, 0.0, 0.0};
  publishRaw(4);
  seqlockWrite(*raw.p, words);
  EXPECT_EQ(reader.latest().status, SceneTruthStatus::kInvalid);
  EXPECT_EQ(reader.counters().notUnitQuaternion, 1u);

  v.cTg.q = {1.0, 0.0, 0.0, 0.0};
  publishRaw(5);
  words[st::kPresence] = 8;
  words[st::kChecksum] = st::checksum(words);
  seqlockWrite(*raw.p, words);
  EXPECT_EQ(reader.latest().status, SceneTruthStatus::kInvalid);
  EXPECT_EQ(reader.counters().badPresence, 1u);

  // A vision record's header (another magic) is not a scene truth.
  raw.p->header.store(vision_shm::kHeaderWord, std::memory_order_relaxed);
  EXPECT_EQ(reader.latest().status, SceneTruthStatus::kInvalid);
  EXPECT_EQ(reader.counters().badHeader, 1u);
  EXPECT_EQ(reader.counters().newSamples, 1u);
}

TEST(SceneTruth, GivenASegmentNotYetStampedWhenReadThenNoSampleAndAfterSamplesAZeroHeaderIsInvalid) {
  Writer writer(uniqueName("unstamped"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  SceneTruthReader reader(configFor(writer.name));
  RawRecord raw(writer.name);
  raw.p->header.store(0, std::memory_order_relaxed);  // as between ftruncate and the first store
  EXPECT_EQ(reader.latest().status, SceneTruthStatus::kNoSample);
  EXPECT_EQ(reader.counters().notYetWritten, 1u);
  EXPECT_EQ(reader.counters().badHeader, 0u);

  raw.p->header.store(st::kHeaderWord, std::memory_order_relaxed);
  const isc_vision_pose cMo = pose(0.9, 0.4), cMg = pose(0.7, 0.1);
  ASSERT_EQ(isc_scene_truth_publish(writer.w, &cMo, &cMg, 3u, 1.0), 0);
  ASSERT_EQ(reader.latest().status, SceneTruthStatus::kNewSample);

  raw.p->header.store(0, std::memory_order_relaxed);
  EXPECT_EQ(reader.latest().status, SceneTruthStatus::kInvalid);
  EXPECT_EQ(reader.counters().badHeader, 1u);
}

TEST(SceneTruth, GivenAWriterDeadMidWriteWhenReadThenTheReaderGivesUpBoundedAndTheNextWriterRepairsIt) {
  Writer writer(uniqueName("dead"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  const isc_vision_pose p = pose(0.8, 0.0);
  ASSERT_EQ(isc_scene_truth_publish(writer.w, &p, &p, 3u, 1.0), 0);
  SceneTruthReader reader(configFor(writer.name));
  ASSERT_EQ(reader.latest().status, SceneTruthStatus::kNewSample);
  {
    RawRecord raw(writer.name);
    raw.p->seqlock.fetch_add(1);  // odd forever: died mid-write
  }
  ASSERT_EQ(isc_scene_truth_publish(writer.w, &p, &p, 3u, 1.5), 0);  // its next write repairs it
  EXPECT_EQ(reader.latest().status, SceneTruthStatus::kNewSample);
  {
    RawRecord raw(writer.name);
    raw.p->seqlock.fetch_add(1);
  }
  EXPECT_EQ(reader.latest().status, SceneTruthStatus::kInconsistent);
  EXPECT_EQ(reader.counters().busy, 1u);
  isc_scene_truth_writer* next = isc_scene_truth_writer_open(writer.name.c_str(), 0640, nullptr, nullptr, 0);
  ASSERT_NE(next, nullptr);
  EXPECT_EQ(isc_scene_truth_sequence(next), 2u);  // continues the sequence
  ASSERT_EQ(isc_scene_truth_publish(next, &p, &p, 3u, 2.0), 0);
  EXPECT_EQ(reader.latest().truth.sequence, 3u);
  isc_scene_truth_writer_close(next, 0);
}

TEST(SceneTruth, GivenASegmentOfAnotherOwnerOrWorldWritableWhenOpenedThenItIsRefusedNamingWhy) {
  Writer writer(uniqueName("owner"));
  ASSERT_NE(writer.w, nullptr) << writer.err;
  SceneTruthReaderConfig config = configFor(writer.name);
  EXPECT_NO_THROW(SceneTruthReader{config});
  config.writer = {::getuid() + 1000, static_cast<gid_t>(-1)};
  try {
    SceneTruthReader reader(config);
    ADD_FAILURE() << "read a segment of another user";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("owned by uid"), std::string::npos) << e.what();
  }
  config.writer = {static_cast<uid_t>(-1), ::getgid() + 1000};
  EXPECT_THROW(SceneTruthReader{config}, std::runtime_error);
  const int fd = ::shm_open(writer.name.c_str(), O_RDWR, 0);
  ASSERT_EQ(::fchmod(fd, 0646), 0);  // someone loosened it
  ::close(fd);
  EXPECT_THROW(SceneTruthReader{configFor(writer.name)}, std::runtime_error);
  try {
    SceneTruthReader reader(configFor("/isc_test_truth_does_not_exist"));
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/isc_test_truth_does_not_exist"), std::string::npos) << e.what();
  }
}

/// In a child process: a SIGBUS fails the test only.
TEST(SceneTruth, GivenATruncatedSegmentWhenReadThenUntrustedAndAReCreatedOneIsReopened) {
  const std::string name = uniqueName("truncate");
  ::shm_unlink(name.c_str());
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    isc_scene_truth_writer* w = isc_scene_truth_writer_open(name.c_str(), 0640, nullptr, nullptr, 0);
    if (w == nullptr) _exit(2);
    SceneTruthReader reader(configFor(name));
    const isc_vision_pose p = pose(0.6, 0.0);
    if (isc_scene_truth_publish(w, &p, &p, 3u, 1.0) != 0) _exit(3);
    if (reader.latest().status != SceneTruthStatus::kNewSample) _exit(4);
    const int fd = ::shm_open(name.c_str(), O_RDWR, 0);
    if (fd < 0 || ::ftruncate(fd, 0) != 0) _exit(5);
    ::close(fd);
    if (reader.latest().status != SceneTruthStatus::kUntrusted) _exit(6);  // would be SIGBUS
    isc_scene_truth_writer_close(w, 1);
    w = isc_scene_truth_writer_open(name.c_str(), 0640, nullptr, nullptr, 0);
    if (w == nullptr) _exit(7);
    const isc_vision_pose q = pose(0.75, 0.0);
    if (isc_scene_truth_publish(w, &q, &q, 3u, 2.0) != 0) _exit(8);
    if (!reader.reopen()) _exit(9);
    const SceneTruthReading r = reader.latest();
    if (r.status != SceneTruthStatus::kNewSample || r.truth.cTo.p[2] != 0.75) _exit(10);
    if (reader.reopen()) _exit(11);  // nothing changed since
    isc_scene_truth_writer_close(w, 1);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ::shm_unlink(name.c_str());
}

#ifdef ISC_SCENE_TRUTH_C_CLIENT_PATH
TEST(SceneTruth, GivenAPlainCClientWhenItPublishesThenTheReaderReadsIt) {
  const std::string name = uniqueName("c_client");
  ::shm_unlink(name.c_str());
  const std::string command = std::string(ISC_SCENE_TRUTH_C_CLIENT_PATH) + " " + name;
  ASSERT_EQ(std::system(command.c_str()), 0);
  SceneTruthReader reader(configFor(name));
  const SceneTruthReading r = reader.latest();
  ASSERT_EQ(r.status, SceneTruthStatus::kNewSample);
  EXPECT_EQ(r.truth.sequence, 3u);
  EXPECT_TRUE(r.truth.objectPresent && r.truth.gripperPresent);
  ::shm_unlink(name.c_str());
}
#endif

}  // namespace
}  // namespace isc::drivers
