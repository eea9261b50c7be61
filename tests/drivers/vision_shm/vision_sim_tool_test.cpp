// isc-vision-sim end to end: the tool publishes through the C writer library, the
// firmware's reader sees valid, moving, fresh samples.
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>

#include "drivers/vision_shm/vision_shm_reader.hpp"

#ifdef ISC_VISION_SIM_PATH
namespace isc::drivers {
namespace {

int run(const std::string& args) {
  return std::system((std::string(ISC_VISION_SIM_PATH) + " " + args).c_str());
}

TEST(VisionSimTool, PublishesMovingValidPosesAt30Hz) {
  const std::string name = "/isc_test_tool_" + std::to_string(::getpid());
  ::shm_unlink(name.c_str());
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl(ISC_VISION_SIM_PATH, ISC_VISION_SIM_PATH, "--name", name.c_str(), "--duration", "0.6",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::optional<VisionShmReader> reader;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!reader && std::chrono::steady_clock::now() < deadline) {
    try {
      reader.emplace(VisionShmReaderConfig{name, 16, 1e-6});
    } catch (const std::runtime_error&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  ASSERT_TRUE(reader.has_value());
  int fresh = 0;
  hal::VisionSample first{};
  hal::VisionSample last{};
  int status = 0;
  while (::waitpid(child, &status, WNOHANG) != child && std::chrono::steady_clock::now() < deadline) {
    const hal::VisionReading r = reader->latest();
    if (r.status == hal::VisionReadStatus::kNewSample) {
      if (fresh++ == 0) first = r.sample;
      last = r.sample;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ::shm_unlink(name.c_str());
  EXPECT_GE(fresh, 5);  // ~18 published in 0.6 s
  EXPECT_GT(last.sequence, first.sequence);
  EXPECT_GT(last.captureTime, first.captureTime);
  EXPECT_NE(last.cTo.p, first.cTo.p);
  EXPECT_EQ(last.cToQuality, hal::PoseQuality::kOk);
  EXPECT_NEAR(last.cTo.p.z(), 0.6, 1e-12);
  EXPECT_EQ(reader->counters().badChecksum + reader->counters().notUnitQuaternion, 0u);
}

TEST(VisionSimTool, BadArgumentsExitTwo) {
  EXPECT_EQ(WEXITSTATUS(run("--name /x 2>/dev/null")), 2);
  EXPECT_EQ(WEXITSTATUS(run("--name /x --duration -1 2>/dev/null")), 2);
  EXPECT_EQ(WEXITSTATUS(run("--bogus 1 2>/dev/null")), 2);
}

}  // namespace
}  // namespace isc::drivers
#endif

#ifdef ISC_VISION_C_CLIENT_PATH
namespace isc::drivers {
namespace {
TEST(VisionWriterCApi, APlainCProgramPublishesToTheReader) {
  const std::string name = "/isc_test_c_client_" + std::to_string(::getpid());
  ::shm_unlink(name.c_str());
  const int rc = std::system((std::string(ISC_VISION_C_CLIENT_PATH) + " " + name).c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << rc;
  VisionShmReader reader({name, 16, 1e-6});
  const hal::VisionReading r = reader.latest();
  ::shm_unlink(name.c_str());
  ASSERT_EQ(r.status, hal::VisionReadStatus::kNewSample);
  EXPECT_EQ(r.sample.sequence, 3u);
  EXPECT_NEAR(r.sample.cTo.p.x(), 0.013, 1e-12);
  EXPECT_EQ(r.sample.cTgQuality, hal::PoseQuality::kDegraded);
  EXPECT_NEAR(r.sample.cTg.R(1, 1), -1.0, 1e-12);  // 180 deg about x
}
}  // namespace
}  // namespace isc::drivers
#endif
