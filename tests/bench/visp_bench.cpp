// What the ViSP tracker costs per image of the cell's 640x480 camera (docs/vision.md,
// "Accuracy"): BM_TagDetect640x480 detects and estimates the object's tag and the
// gripper's two tags (detection, per-tag pose, the joint fit), BM_TagRender640x480 is the
// simulated camera's frame (the sim: source and isc-sim's lock-step hook pay both).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "tools/visp_tracker/tag_scene_renderer.hpp"
#include "tools/visp_tracker/tag_tracker.hpp"

namespace isc::visp {
namespace {

TrackerConfig benchConfig() {
  TrackerConfig c;  // 640x480, px = py = 400 (config/vision/camera.xml)
  c.object.tags = {TagPlacement{0, 0.10, Pose::identity()}};
  Pose left, right;
  left.p = Vec3(-0.04, 0.0, 0.0);
  right.p = Vec3(0.04, 0.0, 0.0);
  c.gripper.tags = {TagPlacement{1, 0.05, left}, TagPlacement{2, 0.05, right}};
  return c;
}

SceneTruth benchScene() {
  SceneTruth t;
  const Mat3 facing = Eigen::AngleAxisd(M_PI + 0.5, Vec3::UnitX()).toRotationMatrix();
  t.cTo = Pose{facing, Vec3(0.05, 0.04, 0.8)};
  t.cTg = Pose{Eigen::AngleAxisd(M_PI - 0.3, Vec3::UnitX()).toRotationMatrix(), Vec3(-0.08, -0.05, 0.6)};
  return t;
}

void BM_TagDetect640x480(benchmark::State& state) {
  const TrackerConfig config = benchConfig();
  TagSceneRenderer renderer(config);
  TagTracker tracker(config);
  const GrayImage image = renderer.render(benchScene(), 0);
  if (tracker.track(image, 0.0).gripper.tagsUsed != 2) state.SkipWithError("the bench scene's tags were not all found");
  for (auto _ : state) benchmark::DoNotOptimize(tracker.track(image, 0.0));
}
BENCHMARK(BM_TagDetect640x480)->Unit(benchmark::kMillisecond);

void BM_TagRender640x480(benchmark::State& state) {
  TagSceneRenderer renderer(benchConfig());
  const SceneTruth scene = benchScene();
  GrayImage image;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    renderer.render(scene, frame++, image);
    benchmark::DoNotOptimize(image.pixels.data());
  }
}
BENCHMARK(BM_TagRender640x480)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace isc::visp
