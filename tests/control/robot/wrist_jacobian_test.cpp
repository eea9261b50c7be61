#include "control/robot/wrist_jacobian.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <random>

#include "tests/support/test_data.hpp"

namespace isc {
namespace {

using test::randomWithinLimits;

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// The flange Jacobian with its reference point moved to the wrist centre, built from
/// flangeJacobian (an independent path): v_w = v_f + ω × (p_w − p_f).
Mat6 movedToWristCentre(const LinkFrames& frames) {
  const Mat6 Jf = flangeJacobian(frames);
  Mat6 T = Mat6::Identity();
  T.topRightCorner<3, 3>() = -skew(frames.frame[3].p - frames.flange().p);
  return T * Jf;
}

class WristJacobianTest : public ::testing::Test {
 protected:
  ViperModel model = test::viper850();
};

TEST_F(WristJacobianTest, BlocksAreTheFlangeJacobianMovedToTheWristCentre) {
  std::mt19937_64 rng(41);
  for (int n = 0; n < 2000; ++n) {
    LinkFrames frames;
    linkFrames(model, randomWithinLimits(model.limits(), rng), frames);
    const Mat6 Jw = movedToWristCentre(frames);
    const WristCentreJacobian J = wristCentreJacobian(frames);
    const Mat3 zero = Jw.topRightCorner<3, 3>();  // the wrist axes pass through p_w
    const Mat3 A = Jw.topLeftCorner<3, 3>();
    const Mat3 C = Jw.bottomLeftCorner<3, 3>();
    const Mat3 B = Jw.bottomRightCorner<3, 3>();
    EXPECT_LT(zero.norm(), 1e-14);
    EXPECT_LT((A - J.A).norm(), 1e-14);
    EXPECT_LT((C - J.C).norm(), 1e-14);
    EXPECT_LT((B - J.B).norm(), 1e-14);
    const double det = flangeJacobian(frames).determinant();
    EXPECT_NEAR(J.detA * J.detB, det, 1e-12 + 1e-10 * std::fabs(det));
  }
}

TEST_F(WristJacobianTest, UndampedSolveIsTheInverseTransposeAwayFromSingularities) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal;
  int checked = 0;
  for (int n = 0; n < 2000; ++n) {
    LinkFrames frames;
    linkFrames(model, randomWithinLimits(model.limits(), rng), frames);
    const WristCentreJacobian J = wristCentreJacobian(frames);
    if (std::fabs(J.detA) < 1e-3 || std::fabs(J.detB) < 0.05) continue;
    JointVector g;
    for (int i = 0; i < 6; ++i) g[i] = normal(rng);
    const Vec6 x = dampedTransposeSolve(J, g, 1e-20);
    const Vec6 reference = movedToWristCentre(frames).transpose().fullPivLu().solve(g);
    EXPECT_LT((x - reference).norm(), 1e-9 * (1.0 + reference.norm()));
    // Cramer's rule, the corrector's path outside the damping band, is the same solve.
    EXPECT_LT((transposeSolve(J, g) - reference).norm(), 1e-9 * (1.0 + reference.norm()));
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST_F(WristJacobianTest, DampedSolveStaysBoundedAtTheWristSingularity) {
  // sin q5 = 0: B is singular; the damped least squares bounds |x_ω| by |g_ω| / (2μ).
  const JointVector q = (JointVector() << 0.3, -0.9, 2.0, 0.7, 0.0, -0.4).finished();
  LinkFrames frames;
  linkFrames(model, q, frames);
  const WristCentreJacobian J = wristCentreJacobian(frames);
  ASSERT_LT(std::fabs(J.detB), 1e-12);
  const double mu = 0.02;
  const JointVector g = (JointVector() << 0.0, 0.0, 0.0, 1.0, -2.0, 0.5).finished();
  const Vec6 x = dampedTransposeSolve(J, g, mu * mu);
  ASSERT_TRUE(x.allFinite());
  EXPECT_LE(x.tail<3>().norm(), g.tail<3>().norm() / (2.0 * mu) * (1.0 + 1e-9));
  // Along the directions B still spans, the solve is (nearly) exact: Bᵀ x_ω ≈ g_ω there.
  const Vec3 residual = J.B.transpose() * x.tail<3>() - g.tail<3>();
  const Eigen::JacobiSVD<Mat3> svd(J.B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  EXPECT_LT(std::fabs(svd.matrixV().col(0).dot(residual)), 1e-3);
}

}  // namespace
}  // namespace isc
