// isc-visp-tracker end to end: a simulator's scene truth (isc_scene_truth.h) in, the
// tracker as its own process (--source sim:/SHM), and the firmware's VisionShmReader
// reading what it publishes: valid samples, capture times on this machine's
// CLOCK_MONOTONIC (the truth's), poses near the truth; frames.csv written.
#include <fcntl.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "drivers/vision_shm/isc_scene_truth.h"
#include "drivers/vision_shm/vision_shm_reader.hpp"
#include "tests/tools/visp_tracker/visp_test_config.hpp"
#include "tools/visp_tracker/pose_record.hpp"
#include "tools/visp_tracker/tag_scene_renderer.hpp"
#include "tools/visp_tracker/tracker_config.hpp"

extern char** environ;

namespace isc::visp {
namespace {

using testing::facing;

/// The test's configuration file: the cell's camera file, one object and one gripper tag.
std::string writeConfig(const std::string& dir) {
  const std::string path = dir + "/tracker.toml";
  std::ofstream f(path);
  f << "[camera]\nintrinsics_file = \"" << ISC_SOURCE_DIR << "/config/vision/camera.xml\"\n"
    << "camera_name = \"isc_cell_camera\"\nprojection = \"without_distortion\"\nwidth_px = 640\nheight_px = 480\n"
    << "rate_hz = 30.0\n[detector]\nfamily = \"tag36h11\"\nmax_reprojection_error_px = 2.0\n"
    << "degraded_reprojection_error_px = 1.0\n"
    << "[[object.tag]]\nid = 0\nsize_m = 0.10\nposition_m = [0.0, 0.0, 0.0]\nrpy_rad = [0.0, 0.0, 0.0]\n"
    << "[[gripper.tag]]\nid = 1\nsize_m = 0.06\nposition_m = [0.0, 0.0, 0.0]\nrpy_rad = [0.0, 0.0, 0.0]\n"
    << "[output]\noverlay_every = 20\n";
  return path;
}

TEST(IscVispTracker, GivenASimulatorsSceneTruthWhenTheTrackerRunsThenTheFirmwaresReaderGetsTimelySamplesNearTheTruth) {
  const std::string pid = std::to_string(::getpid());
  const std::string truthName = "/isc_test_e2e_truth_" + pid, visionName = "/isc_test_e2e_vision_" + pid;
  char dirTemplate[] = "/tmp/isc_visp_e2e_XXXXXX";
  ASSERT_NE(::mkdtemp(dirTemplate), nullptr);
  const std::string dir = dirTemplate;
  const std::string config = writeConfig(dir);
  ::shm_unlink(truthName.c_str());
  ::shm_unlink(visionName.c_str());
  char err[256] = {};
  isc_scene_truth_writer* truth = isc_scene_truth_writer_open(truthName.c_str(), 0640, nullptr, err, sizeof err);
  ASSERT_NE(truth, nullptr) << err;
  const Pose cTo = facing(0.7, 0.5, Vec3(0.05, 0.03, 0.0));
  const Pose cTg = facing(0.55, -0.3, Vec3(-0.08, -0.05, 0.0));
  const isc_vision_pose o = toRecord(cTo), g = toRecord(cTg);
  // The simulator: a truth every 5 ms, stamped now.
  std::atomic<bool> stop{false};
  std::thread simulator([&] {
    while (!stop.load()) {
      isc_scene_truth_publish(truth, &o, &g, ISC_SCENE_OBJECT | ISC_SCENE_GRIPPER, isc_vision_clock_now());
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const std::string source = "sim:" + truthName;
  std::vector<std::string> args{ISC_VISP_TRACKER_PATH, "--config", config, "--source", source, "--name", visionName,
                                "--duration", "2", "--out", dir + "/out"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  const double start = isc_vision_clock_now();
  ASSERT_EQ(::posix_spawn(&child, argv[0], nullptr, nullptr, argv.data(), environ), 0);

  std::unique_ptr<drivers::VisionShmReader> reader;
  std::vector<hal::VisionSample> samples;
  std::vector<double> readAt;
  int status = 0;
  for (;;) {
    const pid_t done = ::waitpid(child, &status, WNOHANG);
    if (!reader) {
      try {
        drivers::VisionShmReaderConfig c;
        c.name = visionName;
        reader = std::make_unique<drivers::VisionShmReader>(c);
      } catch (const std::exception&) {  // not created yet
      }
    }
    if (reader) {
      const hal::VisionReading r = reader->latest();
      if (r.status == hal::VisionReadStatus::kNewSample) {
        samples.push_back(r.sample);
        readAt.push_back(isc_vision_clock_now());
      }
      EXPECT_NE(r.status, hal::VisionReadStatus::kInvalid);
    }
    if (done == child) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  stop.store(true);
  simulator.join();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  // 2 s at up to 30 Hz; a loaded 2-core machine renders and tracks far more slowly (one
  // frame in 300 ms seen): the test is about what arrives, not how fast.
  EXPECT_GE(samples.size(), 3u);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const hal::VisionSample& s = samples[i];
    EXPECT_GE(s.captureTime, start - 0.01) << i;  // the truth's CLOCK_MONOTONIC time, not another clock's
    EXPECT_LE(s.captureTime, readAt[i]) << i;
    EXPECT_LT(readAt[i] - s.captureTime, 1.5) << i;  // the render-and-track time, not another clock's offset
    if (i > 0) {
      EXPECT_GT(s.captureTime, samples[i - 1].captureTime) << i;
    }
    EXPECT_EQ(s.cToQuality, hal::PoseQuality::kOk) << i;
    // The first image of a lone tag may fit both planar solutions: degraded until tracked.
    if (i > 0) {
      EXPECT_EQ(s.cTgQuality, hal::PoseQuality::kOk) << i;
    }
    EXPECT_LT((s.cTo.p - cTo.p).norm(), 0.005) << i;
    EXPECT_LT((s.cTg.p - cTg.p).norm(), 0.005) << i;
    EXPECT_LT(Eigen::AngleAxisd(s.cTo.R.transpose() * cTo.R).angle(), 0.02) << i;
  }
  std::ifstream frames(dir + "/out/frames.csv");
  std::string header;
  ASSERT_TRUE(std::getline(frames, header));
  EXPECT_EQ(header.rfind("frame,source_time_s,capture_time_s,detection_time_s,latency_ms", 0), 0u) << header;
  int lines = 0;
  for (std::string line; std::getline(frames, line);) ++lines;
  EXPECT_EQ(static_cast<std::size_t>(lines), samples.size() + (samples.size() < static_cast<std::size_t>(lines) ? 1u : 0u))
      << "one line per published frame (the reader may miss the last)";
  EXPECT_TRUE(std::ifstream(dir + "/out/overlay_000000.png").good());

  isc_scene_truth_writer_close(truth, 1);
  ::shm_unlink(visionName.c_str());
  std::system(("rm -rf " + dir).c_str());
}

TEST(IscVispTracker, GivenNoSceneTruthSegmentWhenStartedThenItExitsOneNamingIt) {
  const std::string missing = "/isc_test_no_truth_" + std::to_string(::getpid());
  char dirTemplate[] = "/tmp/isc_visp_e2e_XXXXXX";
  ASSERT_NE(::mkdtemp(dirTemplate), nullptr);
  const std::string command = std::string(ISC_VISP_TRACKER_PATH) + " --config " + writeConfig(dirTemplate) +
                              " --source sim:" + missing + " --duration 1 > " + dirTemplate + "/err.txt 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::ifstream err(std::string(dirTemplate) + "/err.txt");
  std::string text;
  for (std::string line; std::getline(err, line);) text += line + "\n";
  EXPECT_NE(text.find(missing), std::string::npos) << text;
  std::system((std::string("rm -rf ") + dirTemplate).c_str());
}

/// images:DIR: three rendered frames as PGM with their recorded times (a recording's
/// clock, far from this machine's), replayed: all tracked, published with the recorded
/// spacing on CLOCK_MONOTONIC, the source's own times kept in frames.csv.
TEST(IscVispTracker, GivenAFolderOfFramesWithTheirTimesWhenReplayedThenEachIsTrackedAndStampedOnThisClock) {
  char dirTemplate[] = "/tmp/isc_visp_images_XXXXXX";
  ASSERT_NE(::mkdtemp(dirTemplate), nullptr);
  const std::string dir = dirTemplate;
  TrackerConfig config = testing::testConfig();
  config.gripper.tags = {TagPlacement{1, 0.06, Pose::identity()}};
  TagSceneRenderer camera(config);
  SceneTruth truth;
  truth.cTo = facing(0.7, 0.5, Vec3(0.05, 0.03, 0.0));
  truth.cTg = facing(0.55, -0.3, Vec3(-0.08, -0.05, 0.0));
  std::ofstream times(dir + "/times.csv");
  times << "file,capture_time_s\n";
  for (int k = 0; k < 3; ++k) {
    const GrayImage image = camera.render(truth, static_cast<std::uint64_t>(k));
    const std::string file = "frame_" + std::to_string(k) + ".pgm";
    std::ofstream pgm(dir + "/" + file, std::ios::binary);
    pgm << "P5\n" << image.width << " " << image.height << "\n255\n";
    pgm.write(reinterpret_cast<const char*>(image.pixels.data()), static_cast<std::streamsize>(image.pixels.size()));
    times << file << "," << 1000.0 + 0.1 * k << "\n";
  }
  times.close();
  const std::string vision = "/isc_test_images_vision_" + std::to_string(::getpid());
  const std::string command = std::string(ISC_VISP_TRACKER_PATH) + " --config " + writeConfig(dir) + " --source images:" +
                              dir + " --name " + vision + " --out " + dir + "/out > " + dir + "/log.txt 2>&1";
  const double before = isc_vision_clock_now();
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream frames(dir + "/out/frames.csv");
  std::string line;
  ASSERT_TRUE(std::getline(frames, line));
  std::vector<std::vector<std::string>> rows;
  while (std::getline(frames, line)) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_NEAR(std::stod(rows[k][1]), 1000.0 + 0.1 * static_cast<double>(k), 1e-9);  // source_time_s: recorded
    const double capture = std::stod(rows[k][2]);
    EXPECT_GT(capture, before);                                                       // on this machine's clock
    EXPECT_NEAR(capture - std::stod(rows[0][2]), 0.1 * static_cast<double>(k), 1e-6);  // the recorded spacing
    EXPECT_TRUE(rows[k][5] == "0;1" || rows[k][5] == "1;0") << rows[k][5];            // ids_seen
    EXPECT_EQ(rows[k][7], "0");                                                       // object quality ok
  }
  ::shm_unlink(vision.c_str());
  std::system(("rm -rf " + dir).c_str());
}

}  // namespace
}  // namespace isc::visp
