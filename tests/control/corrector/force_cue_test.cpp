#include "control/corrector/force_cue.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "control/trajectory/trajectory_editor.hpp"
#include "tests/support/corrector_fixture.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

using test::CorrectorCell;

TEST(ForceCue, ZeroWhenTheCorrectionIsZero) {
  CorrectorCell cell;
  const Trajectory t = cell.initial();
  const ControlPointTwists none{};
  const ForceCue cue = forceCue(t, cell.trajectoryParams.operatorGains, none, 1, ForceCueParameters{});
  EXPECT_EQ(cue.f, Vec3::Zero());
}

TEST(ForceCue, RecoversTheOperatorCommandThatWouldProduceTheCorrection) {
  // Π made by the operator mapping itself: Q†Π must give back that λ.
  CorrectorCell cell;
  const Trajectory t = cell.initial();
  const Vec3 lambda(0.3, -0.2, 0.1);
  ControlPointTwists pi{};
  for (int i = 1; i < t.controlPointCount(); ++i) {
    pi[static_cast<std::size_t>(i)] = operatorTwist(t.position().controlPoint(i),
                                                    cell.trajectoryParams.operatorGains[static_cast<std::size_t>(i)], lambda);
  }
  ForceCueParameters p;
  p.K_tau = Vec3(2.0, 3.0, 4.0);
  const ForceCue cue = forceCue(t, cell.trajectoryParams.operatorGains, pi, 1, p);
  EXPECT_LT((cue.lambdaA - lambda).norm(), 1e-5);
  EXPECT_NEAR(cue.f.x(), 2.0 * lambda.x(), 1e-4);
  EXPECT_NEAR(cue.f.z(), 4.0 * lambda.z(), 1e-4);
}

// The paper's phases 1 and 2 (Sect. IV-A): the operator pushes the trajectory with λ_2
// (or λ_1) until a joint limit is reached; the cue must push back along that direction.
TEST(ForceCue, OpposesAnOperatorCommandThatPushesTheTrajectoryIntoAJointLimit) {
  for (int axis = 0; axis < 2; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      CorrectorCell cell;
      cell.costParams.joint_limits.q_th = JointVector::Constant(0.25);
      auto corrector = cell.corrector();
      Trajectory t = cell.initial();
      const TrajectoryEditor editor(cell.trajectoryParams);
      Vec3 lambda = Vec3::Zero();
      lambda[axis] = sign * 0.5;
      const ControlPointTwists none{};
      // Push until the trajectory's cost switches on.
      double H = 0.0;
      int k = 0;
      for (; k < 20000 && H <= 1e-6; ++k) {
        editor.apply(t, 0.0, lambda, none, 1e-3);
        if (k % 50 == 0) H = corrector->fullPass(t, 0.0, cell.baseToObject, cell.q0, cell.cameraFrames).integratedCost;
      }
      ASSERT_GT(H, 1e-6) << "axis " << axis << " sign " << sign << ": no constraint reached";
      const CorrectionResult& r = corrector->fullPass(t, 0.0, cell.baseToObject, cell.q0, cell.cameraFrames);
      const ForceCue cue = forceCue(t, cell.trajectoryParams.operatorGains, r.twist, r.firstMovable, ForceCueParameters{});
      EXPECT_LT(cue.f.dot(lambda), 0.0) << "axis " << axis << " sign " << sign << " f = " << cue.f.transpose();
    }
  }
}

// Q†_W by another route: the 6m×3 matrix S·Q (S = diag(I₃, ℓI₃) per point, W = S²) stacked
// in full and solved by Eigen's complete orthogonal decomposition (the minimum-norm least
// squares solution, no normal equations), against forceCue's 3×3 accumulation.
Vec3 weightedLeastSquares(const Trajectory& t, const std::array<double, kMaxControlPoints>& gains,
                          const ControlPointTwists& pi, int first, double l, bool angularOnly = false) {
  const int rows = 6 * (t.controlPointCount() - first);
  Eigen::MatrixXd A(rows, 3);
  Eigen::VectorXd b(rows);
  for (int i = first; i < t.controlPointCount(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    MotionDirectionMatrix Qi = gains[k] * motionDirections(t.position().controlPoint(i));
    Qi.bottomRows<3>() *= l;
    A.middleRows<6>(6 * (i - first)) = Qi;
    b.segment<3>(6 * (i - first)) = angularOnly ? Vec3::Zero() : pi[k].linear;
    b.segment<3>(6 * (i - first) + 3) = l * pi[k].angular;
  }
  return A.completeOrthogonalDecomposition().solve(b);
}

ControlPointTwists randomTwists(int first, int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 0.01);
  ControlPointTwists pi{};
  for (int i = first; i < n; ++i) {
    pi[static_cast<std::size_t>(i)].linear = Vec3(g(rng), g(rng), g(rng));
    pi[static_cast<std::size_t>(i)].angular = Vec3(g(rng), g(rng), g(rng)) * 5.0;
  }
  return pi;
}

TEST(ForceCue, IsTheWeightedLeastSquaresFitOfTheCorrection) {
  CorrectorCell cell;
  const Trajectory t = cell.initial();
  const auto& gains = cell.trajectoryParams.operatorGains;
  std::mt19937_64 rng(17);
  ForceCueParameters p;
  p.K_tau = Vec3::Ones();
  p.maxForce = 100.0;
  p.regularisation = 1e-12;  // ε → 0: the exact least-squares solution
  for (const double l : {0.05, 0.15, 0.3, 1.0, 3.0}) {
    p.rotationLength = l;
    for (int trial = 0; trial < 20; ++trial) {
      const int first = 1 + trial % 5;
      const ControlPointTwists pi = randomTwists(first, t.controlPointCount(), rng);
      const ForceCue cue = forceCue(t, gains, pi, first, p);
      const Vec3 expected = weightedLeastSquares(t, gains, pi, first, l);
      EXPECT_LT((cue.lambdaA - expected).norm(), 1e-7 * (1.0 + expected.norm())) << "l " << l << " trial " << trial;
      const Vec3 angular = weightedLeastSquares(t, gains, pi, first, l, true);
      EXPECT_LT((cue.lambdaAngular - angular).norm(), 1e-7 * (1.0 + angular.norm())) << "l " << l;
      EXPECT_LT((cue.f - cue.lambdaA).norm(), 1e-15 + 1e-12 * cue.lambdaA.norm());  // K_τ = I, no clamp reached
    }
  }
}

TEST(ForceCue, WithUnitLengthIsTheUnweightedPseudoInverse) {
  // ℓ = 1 m: W = I, the cue before the metric was added ((QᵀQ + εI)⁻¹QᵀΠ with the default ε).
  CorrectorCell cell;
  const Trajectory t = cell.initial();
  const auto& gains = cell.trajectoryParams.operatorGains;
  std::mt19937_64 rng(3);
  ForceCueParameters p;
  p.rotationLength = 1.0;
  const ControlPointTwists pi = randomTwists(1, t.controlPointCount(), rng);
  Mat3 QtQ = Mat3::Zero();
  Vec3 QtPi = Vec3::Zero();
  for (int i = 1; i < t.controlPointCount(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const MotionDirectionMatrix Qi = gains[k] * motionDirections(t.position().controlPoint(i));
    Vec6 v;
    v << pi[k].linear, pi[k].angular;
    QtQ += Qi.transpose() * Qi;
    QtPi += Qi.transpose() * v;
  }
  const Vec3 unweighted = (QtQ + p.regularisation * Mat3::Identity()).inverse() * QtPi;
  const ForceCue cue = forceCue(t, gains, pi, 1, p);
  EXPECT_LT((cue.lambdaA - unweighted).norm(), 1e-12 * unweighted.norm());
}

TEST(ForceCue, AsTheLengthVanishesOnlyTheTranslationsCount) {
  // ℓ → 0: λ_1, λ_2 are the least-squares fit of the points' linear velocities by m_1, m_2's
  // linear parts alone, and λ_3 (m_3 has none) goes to 0; the rotations contribute nothing.
  CorrectorCell cell;
  const Trajectory t = cell.initial();
  const auto& gains = cell.trajectoryParams.operatorGains;
  std::mt19937_64 rng(5);
  const ControlPointTwists pi = randomTwists(1, t.controlPointCount(), rng);
  const int rows = 3 * (t.controlPointCount() - 1);
  Eigen::MatrixXd A(rows, 2);
  Eigen::VectorXd b(rows);
  for (int i = 1; i < t.controlPointCount(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const MotionDirectionMatrix Qi = gains[k] * motionDirections(t.position().controlPoint(i));
    A.middleRows<3>(3 * (i - 1)) = Qi.topLeftCorner<3, 2>();
    b.segment<3>(3 * (i - 1)) = pi[k].linear;
  }
  const Eigen::Vector2d linearFit = A.completeOrthogonalDecomposition().solve(b);
  ForceCueParameters p;
  p.rotationLength = 1e-7;  // ℓ² = 1e-14, far below ε = 1e-6: λ_3 ~ ℓ²/ε of the roll
  const ForceCue cue = forceCue(t, gains, pi, 1, p);
  EXPECT_LT((cue.lambdaA.head<2>() - linearFit).norm(), 1e-5 * linearFit.norm());
  EXPECT_LT(std::abs(cue.lambdaA.z()), 1e-3 * linearFit.norm());
  EXPECT_LT(cue.lambdaAngular.norm(), 1e-3 * linearFit.norm());
}

TEST(ForceCue, ARotationOfTheGoalLandsWhereTheMetricSays) {
  // Only the goal movable, placed at x = d e_z (object frame): there m_1 = [e_x; e_y/d],
  // m_2 = [−e_y; e_x/d], m_3 = [0; −e_z/d] are W-orthogonal for every ℓ, so a rotation ω of
  // the goal without translation gives, in closed form,
  //   λ_1 = ω_y ℓ²d/(d² + ℓ²),  λ_2 = ω_x ℓ²d/(d² + ℓ²),  λ_3 = −ω_z d ℓ²/(ℓ² + εd²).
  // All three directions turn the goal at 1/d rad/s per unit λ, so a tilt and a roll of the
  // same rate give the same λ up to ℓ²/(d² + ℓ²) (0.978 at ℓ = 1 m, d = 0.15 m): the tilt's
  // translation, which this Π lacks, is the residual the metric weighs. With the printed
  // m_3 = [0; s] the roll gave 1/d = 6.7 times the tilt's λ at any ℓ (issue #17 §2).
  const double d = 0.15;
  constexpr int n = kMinControlPoints;
  std::array<Vec3, n> x;
  std::array<Quat, n> q;
  for (int i = 0; i < n; ++i) {
    x[static_cast<std::size_t>(i)] = Vec3(0.0, 0.0, d + 0.1 * (n - 1 - i));
    q[static_cast<std::size_t>(i)] = Quat::Identity();
  }
  Trajectory t(n);
  ASSERT_TRUE(t.setControlPoints(x, q));
  std::array<double, kMaxControlPoints> gains{};
  gains[static_cast<std::size_t>(n - 1)] = 1.0;
  ControlPointTwists pi{};
  const Vec3 omega(0.3, -0.5, 0.7);
  pi[static_cast<std::size_t>(n - 1)].angular = omega;
  ForceCueParameters p;
  p.K_tau = Vec3::Ones();
  const double e = p.regularisation;
  for (const double l : {0.05, 0.15, 1.0, 4.0}) {
    p.rotationLength = l;
    const ForceCue cue = forceCue(t, gains, pi, n - 1, p);
    const double tilt = (l * l / d) / (1.0 + l * l / (d * d) + e);  // ℓ²d/(d² + ℓ²) as ε → 0
    EXPECT_NEAR(cue.lambdaA.x(), omega.y() * tilt, 1e-12) << "l " << l;
    EXPECT_NEAR(cue.lambdaA.y(), omega.x() * tilt, 1e-12) << "l " << l;
    EXPECT_NEAR(cue.lambdaA.z(), -omega.z() * (l * l / d) / (l * l / (d * d) + e), 1e-12) << "l " << l;
    EXPECT_EQ(cue.lambdaA, cue.lambdaAngular);
  }
}

TEST(ForceCue, DoesNotAllocate) {
  CorrectorCell cell;
  const Trajectory t = cell.initial();
  ControlPointTwists pi{};
  pi[5].linear = Vec3(0.01, 0.0, 0.0);
  test::NoAllocGuard guard;
  const ForceCue cue = forceCue(t, cell.trajectoryParams.operatorGains, pi, 1, ForceCueParameters{});
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_NE(cue.f, Vec3::Zero());
}

}  // namespace
}  // namespace isc
