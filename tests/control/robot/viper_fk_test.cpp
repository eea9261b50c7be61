// Forward kinematics and Jacobian against ViSP 3.5 (tests/data/viper850_fk_jacobian.csv,
// from ../shared/reference) and against finite differences of our own FK.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "control/robot/viper_kinematics.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/test_data.hpp"

namespace isc {
namespace {

using test::randomWithinLimits;

constexpr double kPi = std::numbers::pi;

/// Angular velocity vector of dR/dq: vee(dR R^T).
Vec3 vee(const Mat3& W) { return Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) * 0.5; }

class ViperFk : public ::testing::Test {
 protected:
  ViperModel model = test::viper850();
};

TEST_F(ViperFk, MatchesViSPReferenceFlangePose) {
  std::vector<std::string> header;
  const auto rows = test::readCsv(test::dataPath("viper850_fk_jacobian.csv"), &header);
  ASSERT_EQ(rows.size(), 200u);
  ASSERT_EQ(header.size(), 6u + 12u + 36u);
  double worst = 0.0;
  for (const auto& row : rows) {
    JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = row[static_cast<std::size_t>(i)];
    const Pose T = flangePose(model, q);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(T.R(r, c) - row[6 + 4 * r + c]));
      worst = std::max(worst, std::fabs(T.p[r] - row[6 + 4 * r + 3]));
    }
  }
  EXPECT_LE(worst, 1e-9);
}

TEST_F(ViperFk, MatchesViSPReferenceJacobian) {
  const auto rows = test::readCsv(test::dataPath("viper850_fk_jacobian.csv"));
  double worst = 0.0;
  for (const auto& row : rows) {
    JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = row[static_cast<std::size_t>(i)];
    const Mat6 J = flangeJacobian(model, q);
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) worst = std::max(worst, std::fabs(J(r, c) - row[18 + 6 * r + c]));
    }
  }
  EXPECT_LE(worst, 1e-9);
}

TEST_F(ViperFk, ReproducesTheDocumentedCheckValue) {
  const JointVector q = (JointVector() << 0, -kPi / 2, kPi, 0, kPi / 2, 0).finished();
  LinkFrames frames;
  linkFrames(model, q, frames);
  EXPECT_TRUE(frames.flange().R.isApprox(Vec3(-1, 1, -1).asDiagonal().toDenseMatrix(), 1e-12));
  EXPECT_TRUE(frames.flange().p.isApprox(Vec3(0.48, 0.0, 0.6084), 1e-12));
  EXPECT_LT((frames.frame[3].p - Vec3(0.48, 0.0, 0.79)).norm(), 1e-12);  // wrist centre
}

TEST_F(ViperFk, LinkFramesAgreeWithFlangePose) {
  std::mt19937_64 rng(3);
  for (int n = 0; n < 100; ++n) {
    const JointVector q = randomWithinLimits(model.limits(), rng);
    LinkFrames frames;
    linkFrames(model, q, frames);
    const Pose T = flangePose(model, q);
    // Two evaluation orders (one chain, or arm and wrist composed): rounding only.
    EXPECT_LT((frames.flange().R - T.R).norm(), 1e-14);
    EXPECT_LT((frames.flange().p - T.p).norm(), 1e-14);
    for (const Pose& F : frames.frame) {
      EXPECT_LT((F.R.transpose() * F.R - Mat3::Identity()).norm(), 1e-14);
    }
  }
}

TEST_F(ViperFk, JacobianMatchesCentralDifferencesOfFk) {
  std::mt19937_64 rng(11);
  constexpr double h = 1e-6;
  double worst = 0.0;
  for (int n = 0; n < 3000; ++n) {
    const JointVector q = randomWithinLimits(model.limits(), rng);
    const Mat6 J = flangeJacobian(model, q);
    const Pose T = flangePose(model, q);
    for (int k = 0; k < 6; ++k) {
      JointVector qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const Pose Tp = flangePose(model, qp), Tm = flangePose(model, qm);
      const Vec3 v = (Tp.p - Tm.p) / (2 * h);
      const Vec3 w = vee((Tp.R - Tm.R) / (2 * h) * T.R.transpose());
      worst = std::max({worst, (v - J.block<3, 1>(0, k)).cwiseAbs().maxCoeff(),
                        (w - J.block<3, 1>(3, k)).cwiseAbs().maxCoeff()});
    }
  }
  EXPECT_LE(worst, 1e-8);
}

TEST_F(ViperFk, PointJacobianOfTheFlangeOriginIsTheLinearJacobian) {
  std::mt19937_64 rng(5);
  const JointVector q = randomWithinLimits(model.limits(), rng);
  LinkFrames frames;
  linkFrames(model, q, frames);
  const auto Jp = pointJacobian(frames, 7, frames.flange().p);
  EXPECT_LT((Jp - flangeJacobian(frames).topRows<3>()).norm(), 1e-15);
  // A point on link 2 does not move with joints 3..6.
  const auto J2 = pointJacobian(frames, 2, frames.frame[1].p + Vec3(0.1, 0.0, 0.0));
  EXPECT_EQ(J2.rightCols<4>().norm(), 0.0);
  EXPECT_GT(J2.leftCols<2>().norm(), 0.0);
}

TEST_F(ViperFk, DoesNotAllocate) {
  std::mt19937_64 rng(1);
  const JointVector q = randomWithinLimits(model.limits(), rng);
  LinkFrames frames;
  Pose T;
  Mat6 J;
  test::NoAllocGuard guard;
  T = flangePose(model, q);
  linkFrames(model, q, frames);
  J = flangeJacobian(model, q);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_TRUE(T.p.allFinite() && J.allFinite());
}

}  // namespace
}  // namespace isc
