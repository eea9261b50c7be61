// The simulated camera and the tracker together: a known pose rendered and tracked back
// within the accuracy the sweep measures (docs/vision.md), the same seed giving the same
// bytes and poses, a detection whose corners do not fit rejected.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/tools/visp_tracker/visp_test_config.hpp"
#include "tools/visp_tracker/tag_scene_renderer.hpp"
#include "tools/visp_tracker/tag_tracker.hpp"

namespace isc::visp {
namespace {

using testing::facing;
using testing::testConfig;

double angleBetween(const Mat3& a, const Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(VispRenderTrack, GivenTagsAtAKnownPoseWhenRenderedAndTrackedThenThePoseComesBack) {
  const TrackerConfig config = testConfig();
  TagSceneRenderer renderer(config);
  TagTracker tracker(config);
  SceneTruth truth;
  truth.cTo = facing(0.6, 0.5, Vec3(0.05, -0.03, 0.0));
  truth.cTg = facing(0.5, -0.3, Vec3(-0.08, 0.06, 0.0));
  const GrayImage image = renderer.render(truth, 0);
  const TrackResult r = tracker.track(image, 12.0);
  EXPECT_EQ(r.captureTime, 12.0);
  ASSERT_EQ(r.object.quality, hal::PoseQuality::kOk);
  ASSERT_EQ(r.gripper.quality, hal::PoseQuality::kOk);
  EXPECT_EQ(r.gripper.tagsUsed, 2);
  // Within the sweep's worst p95 at 0.6 m (docs/vision.md: 0.8 mm, 1.4 deg face-on): a
  // flipped planar solution (tens of degrees) or a frame convention error fails here.
  EXPECT_LT((r.object.pose.p - truth.cTo.p).norm(), 0.0015);
  EXPECT_LT(angleBetween(r.object.pose.R, truth.cTo.R), 1.4 * M_PI / 180.0);
  EXPECT_LT((r.gripper.pose.p - truth.cTg.p).norm(), 0.0015);
  EXPECT_LT(angleBetween(r.gripper.pose.R, truth.cTg.R), 1.4 * M_PI / 180.0);
  EXPECT_LT(r.object.reprojectionErrorPx, config.degradedReprojectionErrorPx);
}

SceneTruth twoBodies() {
  SceneTruth truth;
  truth.cTo = facing(0.7, 0.6, Vec3(0.06, 0.02, 0.0));
  truth.cTg = facing(0.55, -0.4, Vec3(-0.07, -0.04, 0.0));
  return truth;
}

TEST(VispRenderTrack, GivenTheSameSeedAndFrameWhenRenderedTwiceThenTheBytesAndThePosesAreTheSame) {
  const TrackerConfig config = testConfig();
  TagSceneRenderer a(config), b(config);
  const SceneTruth truth = twoBodies();
  const GrayImage first = a.render(truth, 5);
  b.render(truth, 3);  // another frame before: no influence
  const GrayImage second = b.render(truth, 5);
  ASSERT_EQ(first.pixels.size(), 640u * 480u);
  EXPECT_EQ(first.pixels, second.pixels);
  EXPECT_NE(a.render(truth, 6).pixels, first.pixels);  // the next frame's noise differs
  TrackerConfig otherSeed = config;
  otherSeed.render.seed = 8;
  EXPECT_NE(TagSceneRenderer(otherSeed).render(truth, 5).pixels, first.pixels);

  TagTracker t1(config), t2(config);
  const TrackResult r1 = t1.track(first, 1.0), r2 = t2.track(second, 1.0);
  ASSERT_EQ(r1.object.quality, hal::PoseQuality::kOk);
  EXPECT_EQ(r1.object.pose.p, r2.object.pose.p);
  EXPECT_EQ(r1.object.pose.R, r2.object.pose.R);
  EXPECT_EQ(r1.gripper.pose.p, r2.gripper.pose.p);
  EXPECT_EQ(r1.gripper.reprojectionErrorPx, r2.gripper.reprojectionErrorPx);
}

TEST(VispRenderTrack, GivenCornersThatFitWorseThanTheBoundWhenTrackedThenTheTagIsRejectedAndTheBodyLost) {
  const TrackerConfig config = testConfig();
  TagSceneRenderer renderer(config);
  const GrayImage image = renderer.render(twoBodies(), 0);
  TrackerConfig strict = config;  // a bound below what any real detection reaches
  strict.maxReprojectionErrorPx = 0.001;
  strict.degradedReprojectionErrorPx = 0.001;
  TagTracker tracker(strict);
  const TrackResult r = tracker.track(image, 2.0);
  ASSERT_EQ(r.tags.size(), 3u);  // all found and reported ...
  for (const TagObservation& t : r.tags) {
    EXPECT_FALSE(t.accepted) << t.id;
    EXPECT_GT(t.reprojectionErrorPx, strict.maxReprojectionErrorPx);
  }
  EXPECT_EQ(r.object.quality, hal::PoseQuality::kLost);  // ... none used
  EXPECT_EQ(r.gripper.quality, hal::PoseQuality::kLost);
  EXPECT_EQ(r.object.tagsUsed, 0);
}

TEST(VispRenderTrack, GivenABodysTagsThatDisagreeWhenTrackedThenTheJointFitIsRejectedAndTheBodyDegraded) {
  const TrackerConfig rendered = testConfig();
  TrackerConfig believed = rendered;  // the tracker thinks tag 2 sits 3 cm further out than it does
  believed.gripper.tags[1].fTt.p.x() += 0.03;
  TagSceneRenderer renderer(rendered);
  TagTracker tracker(believed);
  const SceneTruth truth = twoBodies();
  const TrackResult r = tracker.track(renderer.render(truth, 0), 3.0);
  int accepted = 0;
  for (const TagObservation& t : r.tags) accepted += t.owner == TagOwner::kGripper && t.accepted ? 1 : 0;
  ASSERT_EQ(accepted, 2);  // each tag alone fits ...
  EXPECT_EQ(r.gripper.quality, hal::PoseQuality::kDegraded);  // ... together they do not
  EXPECT_EQ(r.gripper.tagsUsed, 1);
  EXPECT_LT((r.gripper.pose.p - truth.cTg.p).norm(), 0.04);  // one tag's pose, off by at most the misplacement
  EXPECT_EQ(r.object.quality, hal::PoseQuality::kOk);
}

TEST(VispRenderTrack, GivenABodyOutOfViewOrAbsentWhenTrackedThenItIsLostAndKeepsItsLastPose) {
  const TrackerConfig config = testConfig();
  TagSceneRenderer renderer(config);
  TagTracker tracker(config);
  SceneTruth truth = twoBodies();
  const TrackResult seen = tracker.track(renderer.render(truth, 0), 1.0);
  ASSERT_EQ(seen.gripper.quality, hal::PoseQuality::kOk);
  truth.gripperPresent = false;
  truth.cTo = facing(0.7, 0.6, Vec3(0.0, 0.0, -1.0));  // behind the camera
  const TrackResult r = tracker.track(renderer.render(truth, 1), 1.1);
  EXPECT_TRUE(r.tags.empty());
  EXPECT_EQ(r.object.quality, hal::PoseQuality::kLost);
  EXPECT_EQ(r.gripper.quality, hal::PoseQuality::kLost);
  EXPECT_EQ(r.gripper.pose.p, seen.gripper.pose.p);
}

}  // namespace
}  // namespace isc::visp
