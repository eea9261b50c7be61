#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/robot/reach.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "tests/support/test_data.hpp"

namespace isc {
namespace {

/// The wrist centre's distance from the shoulder point (joint 2's axis, on the side the
/// wrist centre is on), computed as a vector difference: the definition of the reach.
double shoulderDistance(const ViperModel& m, const Pose& flange) {
  const Vec3 pw = flange.p - m.flangeOffset() * flange.R.col(2);
  const Vec3 radial = Vec3(pw.x(), pw.y(), 0.0).normalized();
  return (pw - (m.dh(0).a * radial + Vec3(0.0, 0.0, m.dh(0).d))).norm();
}

/// A flange pose (random orientation) whose wrist centre is at distance r from the shoulder
/// point, in a random direction.
Pose poseAtShoulderDistance(const ViperModel& m, std::mt19937_64& rng, double r) {
  std::normal_distribution<double> g(0.0, 1.0);
  Pose T;
  T.R = Quat(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  const double azimuth = std::uniform_real_distribution<double>(-3.14, 3.14)(rng);
  const Vec3 radial(std::cos(azimuth), std::sin(azimuth), 0.0);
  // In the vertical plane through `radial`, away from the joint-1 axis (so that the shoulder
  // point is the one on this side).
  const double elevation = std::uniform_real_distribution<double>(-1.2, 1.2)(rng);
  const Vec3 arm = r * (std::cos(elevation) * radial + std::sin(elevation) * Vec3::UnitZ());
  const Vec3 pw = m.dh(0).a * radial + Vec3(0.0, 0.0, m.dh(0).d) + arm;
  T.p = pw + m.flangeOffset() * T.R.col(2);
  return T;
}

class Reach : public ::testing::Test {
 protected:
  ViperModel model = test::viper850();
  double margin = 1e-4;
  double outer() const { return model.dh(1).a + model.forearmLength() - margin; }
  double inner() const { return std::fabs(model.dh(1).a - model.forearmLength()) + margin; }
};

TEST_F(Reach, PosesOfTheArmItselfAreLeftAlone) {
  std::mt19937_64 rng(41);
  int left = 0;
  for (int n = 0; n < 2000; ++n) {
    const Pose T = flangePose(model, test::randomWithinLimits(model.limits(), rng));
    const double r = shoulderDistance(model, T);
    if (r > outer() || r < inner()) continue;  // a pose of the arm within the margin of its reach
    const ReachProjection p = projectIntoReach(model, T, margin);
    EXPECT_EQ(p.excess, 0.0);
    EXPECT_EQ(p.flange.p, T.p);
    EXPECT_EQ(p.flange.R, T.R);
    ++left;
  }
  EXPECT_GT(left, 1900);
}

TEST_F(Reach, PosesOutOfReachAreMovedOntoItsBoundaryAlongTheInwardDirection) {
  std::mt19937_64 rng(42);
  int outside = 0, tooClose = 0;
  for (int n = 0; n < 5000; ++n) {
    const double target = std::uniform_real_distribution<double>(0.0, 1.3 * outer())(rng);
    const Pose T = poseAtShoulderDistance(model, rng, n % 5 == 0 ? target * inner() / outer() : target);
    const double r = shoulderDistance(model, T);
    const ReachProjection p = projectIntoReach(model, T, margin);
    // The decision against the vector definition (only rounding apart at the bounds).
    if (std::fabs(r - outer()) < 1e-12 || std::fabs(r - inner()) < 1e-12) continue;
    const bool out = r > outer() || r < inner();
    ASSERT_EQ(p.excess > 0.0, out) << "r=" << r;
    EXPECT_EQ(p.flange.R, T.R);  // orientation kept
    if (!out) {
      EXPECT_EQ(p.flange.p, T.p);
      continue;
    }
    ++(r > outer() ? outside : tooClose);
    // On the boundary, by the excess, and the wrist centre moved radially about the shoulder.
    const double moved = shoulderDistance(model, p.flange);
    EXPECT_NEAR(moved, r > outer() ? outer() : inner(), 1e-12);
    EXPECT_NEAR(p.excess, r > outer() ? r - outer() : inner() - r, 1e-12);
    EXPECT_NEAR(p.inward.norm(), 1.0, 1e-12);
    // A small step of the pose along `inward` lowers the excess by the step (it is the
    // excess's steepest descent direction).
    const double h = 1e-6;
    Pose stepped = T;
    stepped.p += h * p.inward;
    EXPECT_NEAR(projectIntoReach(model, stepped, margin).excess, p.excess - h, 1e-10);
  }
  EXPECT_GT(outside, 500);
  EXPECT_GT(tooClose, 500);
}

}  // namespace
}  // namespace isc
