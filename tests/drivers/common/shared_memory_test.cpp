// Shared-memory segments: permissions, owners, space reservation, and the guard that keeps
// a truncation by another process from killing the mapping's user with SIGBUS.
#include "drivers/common/shared_memory.hpp"

#include <fcntl.h>
#include <grp.h>
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <string>

namespace isc::drivers {
namespace {

std::string uniqueName(const char* what) { return "/isc-test-" + std::string(what) + "-" + std::to_string(getpid()); }

TEST(SharedMemory, RefusesWorldWritableModesAndBadNames) {
  EXPECT_THROW(SharedMemorySegment::create("/isc-test-ww", 64, 0666), std::runtime_error);
  EXPECT_THROW(SharedMemorySegment::create("no-slash", 64, 0600), std::runtime_error);
  EXPECT_THROW(SharedMemorySegment::openReadOnly("/isc-test-does-not-exist"), std::runtime_error);
}

TEST(SharedMemory, AReaderChecksTheOwnerItWasToldToExpect) {
  const std::string name = uniqueName("owner");
  SharedMemorySegment segment = SharedMemorySegment::create(name, 4096, 0640);
  EXPECT_NO_THROW(SharedMemorySegment::openReadOnly(name, {getuid(), getgid()}));
  try {
    SharedMemorySegment::openReadOnly(name, {getuid() + 1, static_cast<gid_t>(-1)});
    ADD_FAILURE() << "accepted a segment of another owner";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("owned by uid"), std::string::npos) << e.what();
  }
  try {
    SharedMemorySegment::openReadOnly(name, {static_cast<uid_t>(-1), getgid() + 1});
    ADD_FAILURE() << "accepted a segment of another group";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("group"), std::string::npos) << e.what();
  }
  segment.unlink();
}

TEST(SharedMemory, TheCreatorGivesTheSegmentItsReadersGroup) {
  // isc-record reads the telemetry ring as its own user in the ring's group (mode 0640):
  // it can read and can neither write nor truncate it (docs/deploy.md).
  const std::string name = uniqueName("group");
  const gid_t group = ::geteuid() == 0 ? 65534 : ::getgid();  // root may give any group
  SharedMemorySegment segment = SharedMemorySegment::create(name, 4096, 0640, group);
  struct stat st {};
  const int fd = shm_open(name.c_str(), O_RDONLY, 0);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(fstat(fd, &st), 0);
  close(fd);
  EXPECT_EQ(st.st_gid, group);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  segment.unlink();
}

TEST(SharedMemory, MoreThanTheFileSystemHoldsIsAClearErrorNotASigbusLater) {
  const long long free = sharedMemoryAvailable();
  ASSERT_GT(free, 0);
  const std::string name = uniqueName("huge");
  try {
    SharedMemorySegment::create(name, static_cast<std::size_t>(free) + (64ull << 20), 0600);
    ADD_FAILURE() << "reserved more than /dev/shm has";
  } catch (const SharedMemoryNoSpace& e) {  // the size problem, which the firmware names by black_box_s
    EXPECT_NE(std::string(e.what()).find("cannot reserve"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ENOSPC"), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not reported as out of space: " << e.what();
  }
  EXPECT_EQ(shm_open(name.c_str(), O_RDONLY, 0), -1) << "the failed segment was left behind";
}

/// GIVEN a readers' group this user is not a member of WHEN the segment is created THEN the
/// error names the step (the group) and the errno (EPERM), and it is not the out-of-space
/// error: a refused fchown (a unit's seccomp filter, a missing membership) must not read as
/// a black box too large. Run in a child that drops to nobody when it is root (root may
/// give any group).
TEST(SharedMemory, ARefusedGroupIsItsOwnErrorWithItsErrnoNotASizeProblem) {
  const std::string name = uniqueName("group");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (geteuid() == 0 && (setgroups(0, nullptr) != 0 || setgid(65534) != 0 || setuid(65534) != 0)) _exit(10);
    gid_t groups[256];
    const int member = getgroups(256, groups);
    for (int k = 0; k < member; ++k) {
      if (groups[k] == 0) _exit(77);  // a member of group 0: nothing to refuse
    }
    if (getgid() == 0) _exit(77);
    try {
      SharedMemorySegment::create(name, 4096, 0640, 0);
      _exit(11);  // accepted
    } catch (const SharedMemoryNoSpace&) {
      _exit(12);  // reported as a size problem
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      if (what.find("group 0") == std::string::npos) _exit(13);
      if (what.find("EPERM") == std::string::npos) _exit(14);
      if (shm_open(name.c_str(), O_RDONLY, 0) != -1) _exit(15);  // left behind
      _exit(0);
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  if (WEXITSTATUS(status) == 77) GTEST_SKIP() << "this user is in group 0";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10 could not drop to nobody, 11 accepted, 12 reported as out of space, "
                                       "13 the group not named, 14 no EPERM, 15 left behind";
  shm_unlink(name.c_str());
}

/// GIVEN a segment mapped by a reader and by a writer WHEN another process truncates it
/// THEN neither dies of SIGBUS: reads see zeros, writes land in private memory, and both
/// mappings' flags tell what happened. Run in a child, so a SIGBUS fails the test only.
TEST(SharedMemory, TruncationUnderTheMappingIsSurvivedAndReported) {
  const std::string name = uniqueName("truncate");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    SharedMemorySegment writer = SharedMemorySegment::create(name, 3 * 4096, 0600);
    std::memset(writer.data(), 0x5A, writer.size());
    SharedMemorySegment reader = SharedMemorySegment::openReadOnly(name);
    const auto* bytes = static_cast<const volatile unsigned char*>(reader.data());
    if (bytes[8191] != 0x5A || reader.truncated() || writer.truncated()) _exit(2);
    const int fd = shm_open(name.c_str(), O_RDWR, 0);
    if (fd < 0 || ftruncate(fd, 0) != 0) _exit(3);
    close(fd);
    if (bytes[8191] != 0) _exit(4);  // would be SIGBUS without the guard
    if (!reader.truncated()) _exit(5);
    static_cast<unsigned char*>(writer.data())[4096] = 1;  // so would this
    if (!writer.truncated()) _exit(6);
    writer.unlink();
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  shm_unlink(name.c_str());
}

TEST(SharedMemory, ASigbusOutsideEveryGuardedMappingStillKills) {
  const std::string name = uniqueName("unguarded");
  SharedMemorySegment guarded = SharedMemorySegment::create(name, 4096, 0600);  // installs the handler
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string other = name + "-raw";
    const int fd = shm_open(other.c_str(), O_CREAT | O_RDWR, 0600);
    if (fd < 0 || ftruncate(fd, 4096) != 0) _exit(3);
    auto* p = static_cast<volatile unsigned char*>(mmap(nullptr, 4096, PROT_READ, MAP_SHARED, fd, 0));
    if (ftruncate(fd, 0) != 0) _exit(4);
    shm_unlink(other.c_str());
    const unsigned char v = p[0];  // not registered: SIGBUS, default action
    _exit(v == 0 ? 5 : 6);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGBUS) << "status " << status;
  shm_unlink((name + "-raw").c_str());
  guarded.unlink();
}

}  // namespace
}  // namespace isc::drivers
