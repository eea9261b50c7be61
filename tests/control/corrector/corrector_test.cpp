// The corrector (eq. 8–12) against independent evidence: finite differences of its own
// sample cost, descent of ∫H du, and the physical meaning of each case.
#include "control/corrector/corrector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "control/math/so3.hpp"
#include "control/robot/manipulability.hpp"
#include "tests/support/corrector_fixture.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

using test::CorrectorCell;

Pose perturbed(const Pose& T, const Vec6& twist, double h) {
  Pose out = T;
  out.p += h * twist.head<3>();
  out.R = (so3Exp(h * twist.tail<3>()) * Quat(T.R)).toRotationMatrix();
  return out;
}

TEST(Corrector, GivenNoActiveCostWhenAPassRunsThenNothingMovesAndTheIntegralIsZero) {
  CorrectorCell cell;
  cell.costParams.joint_limits.q_th = JointVector::Constant(0.05);  // narrow bands, far away
  cell.costParams.singularity.epsilon = 1e-3;
  cell.costParams.singularity.w_min = 1e-5;
  auto corrector = cell.corrector();
  const Trajectory t = cell.initial();
  const CorrectionResult& r = corrector->fullPass(t, 0.0, cell.baseToObject, cell.q0, cell.cameraFrames);
  ASSERT_EQ(r.unreachableSamples, 0);
  EXPECT_EQ(r.integratedCost, 0.0);
  for (const ControlPointTwist& tw : r.twist) {
    EXPECT_EQ(tw.linear, Vec3::Zero());
    EXPECT_EQ(tw.angular, Vec3::Zero());
  }
  EXPECT_EQ(r.magnitude, 0.0);
}

TEST(Corrector, SampleCostGradientMatchesFiniteDifferencesOfThePoseCost) {
  CorrectorCell cell;
  cell.costParams.joint_limits.q_th = JointVector::Constant(1.2);  // wide bands: H > 0 everywhere
  auto corrector = cell.corrector();
  std::mt19937_64 rng(51);
  const Trajectory base = cell.initial();
  int checked = 0;
  for (int n = 0; n < 200 && checked < 60; ++n) {
    const Trajectory t = test::randomlyReshaped(base, 1, 0.1, 0.3, rng);
    const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    const Pose T = cell.baseToObject * t.pose(u);
    JointVector seed = cell.q0;
    Vec6 g;
    SampleWorkspace ws;
    const double H = corrector->model().sampleCost(T, seed, cell.cameraFrames, g, ws);
    if (ws.unreachable || H == 0.0) continue;
    // Far from singularities the damped inverse is the exact one: compare there.
    const JointVector q = seed;
    if (manipulability(cell.arm, q).w < 2 * cell.correctorParams.dampingBand) continue;
    constexpr double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      Vec6 e = Vec6::Zero();
      e[k] = 1.0;
      JointVector sp = q, sm = q;
      Vec6 unused;
      const double Hp = corrector->model().sampleCost(perturbed(T, e, h), sp, cell.cameraFrames, unused);
      const double Hm = corrector->model().sampleCost(perturbed(T, e, -h), sm, cell.cameraFrames, unused);
      EXPECT_NEAR((Hp - Hm) / (2 * h), g[k], 1e-5 * (1.0 + std::fabs(g[k]))) << "axis " << k << " H " << H;
    }
    ++checked;
  }
  EXPECT_GE(checked, 30);
}

// The flange target is bT_g · gT_f: a pure-offset TCP takes a shortcut (one matrix-vector
// product), a rotated one the full pose product. Both must put the flange where it belongs:
// the same flange target through either TCP gives the same cost.
TEST(Corrector, RotatedAndOffsetToolFramesGiveTheSameCostForTheSameFlangeTarget) {
  CorrectorCell offsetCell;
  offsetCell.costParams.joint_limits.q_th = JointVector::Constant(1.2);
  ASSERT_EQ(offsetCell.correctorParams.flangeToGripper.R, Mat3::Identity());
  auto offset = offsetCell.corrector();
  CorrectorCell rotatedCell = offsetCell;
  rotatedCell.correctorParams.flangeToGripper.R = Eigen::AngleAxisd(0.7, Vec3(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  rotatedCell.correctorParams.flangeToGripper.p = Vec3(0.02, -0.01, 0.12);
  auto rotated = rotatedCell.corrector();
  const Pose fTgOffset = offsetCell.correctorParams.flangeToGripper;
  const Pose fTgRotated = rotatedCell.correctorParams.flangeToGripper;
  std::mt19937_64 rng(52);
  const Trajectory base = offsetCell.initial();
  int compared = 0;
  for (int n = 0; n < 100; ++n) {
    const Trajectory t = test::randomlyReshaped(base, 1, 0.1, 0.3, rng);
    const Pose gripperOffset = offsetCell.baseToObject * t.pose(std::uniform_real_distribution<double>(0.0, 1.0)(rng));
    const Pose flange = gripperOffset * fTgOffset.inverse();
    const Pose gripperRotated = flange * fTgRotated;
    JointVector seedA = offsetCell.q0, seedB = offsetCell.q0;
    Vec6 gA, gB;
    const double Ha = offset->model().sampleCost(gripperOffset, seedA, offsetCell.cameraFrames, gA);
    const double Hb = rotated->model().sampleCost(gripperRotated, seedB, offsetCell.cameraFrames, gB);
    EXPECT_NEAR(Ha, Hb, 1e-9 * (1.0 + Ha)) << "n=" << n;
    EXPECT_LT((seedA - seedB).cwiseAbs().maxCoeff(), 1e-9) << "n=" << n;
    compared += Ha > 0.0 ? 1 : 0;
  }
  EXPECT_GT(compared, 50);
}

TEST(Corrector, AStepAlongTheCorrectionLowersTheIntegratedCost) {
  CorrectorCell cell;
  cell.costParams.joint_limits.q_th = JointVector::Constant(0.6);
  auto corrector = cell.corrector();
  std::mt19937_64 rng(52);
  const Trajectory base = cell.initial();
  int checked = 0;
  for (int n = 0; n < 100; ++n) {
    const Trajectory t = test::randomlyReshaped(base, 1, 0.15, 0.6, rng);
    const double uNow = std::uniform_real_distribution<double>(0.0, 0.4)(rng);
    const CorrectionResult r = corrector->fullPass(t, uNow, cell.baseToObject, cell.q0, cell.cameraFrames);
    if (r.integratedCost <= 1e-9 || r.magnitude == 0.0) continue;
    // A step small compared with the correction's size.
    const double eps = 1e-4 / r.magnitude;
    Trajectory moved = t;
    test::applyCorrection(moved, r.twist, eps);
    const CorrectionResult after = corrector->fullPass(moved, uNow, cell.baseToObject, cell.q0, cell.cameraFrames);
    EXPECT_LT(after.integratedCost, r.integratedCost) << "trial " << n;
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(Corrector, RepeatedStepsDriveTheIntegralTowardsZeroWhileTheOperatorHoldsStill) {
  CorrectorCell cell;
  cell.costParams.joint_limits.q_th = JointVector::Constant(0.6);
  auto corrector = cell.corrector();
  std::mt19937_64 rng(53);
  Trajectory t = test::randomlyReshaped(cell.initial(), 1, 0.15, 0.6, rng);
  const double initial = corrector->fullPass(t, 0.0, cell.baseToObject, cell.q0, cell.cameraFrames).integratedCost;
  ASSERT_GT(initial, 1e-6);
  constexpr double dt = 1e-3;
  for (int k = 0; k < 20000; ++k) {
    const CorrectionResult& r = corrector->fullPass(t, 0.0, cell.baseToObject, cell.q0, cell.cameraFrames);
    test::applyCorrection(t, r.twist, dt);
  }
  const double final = corrector->result().integratedCost;
  EXPECT_LT(final, 0.1 * initial) << "initial " << initial;
}

TEST(Corrector, APoseOutOfReachGetsAFiniteCostThatPullsItBack) {
  CorrectorCell cell;
  auto corrector = cell.corrector();
  Trajectory t = cell.initial();
  // Drag the end of the trajectory 1.5 m away: far beyond the arm's reach.
  for (int i = 6; i < t.controlPointCount(); ++i) t.setPosition(i, t.position().controlPoint(i) + Vec3(1.5, 0.0, 0.0));
  const CorrectionResult r = corrector->fullPass(t, 0.0, cell.baseToObject, cell.q0, cell.cameraFrames);
  EXPECT_GT(r.unreachableSamples, 0);
  EXPECT_TRUE(std::isfinite(r.integratedCost));
  EXPECT_GT(r.integratedCost, 0.0);
  for (const ControlPointTwist& tw : r.twist) {
    ASSERT_TRUE(tw.linear.allFinite() && tw.angular.allFinite());
  }
  // The last control point is pulled back towards the object (−x in the object frame here).
  EXPECT_LT(r.twist[static_cast<std::size_t>(t.controlPointCount() - 1)].linear.x(), 0.0);
  Trajectory moved = t;
  test::applyCorrection(moved, r.twist, 1e-3 / r.magnitude);
  EXPECT_LT(corrector->fullPass(moved, 0.0, cell.baseToObject, cell.q0, cell.cameraFrames).integratedCost,
            r.integratedCost);
}

TEST(Corrector, FrozenControlPointsNeverGetACorrection) {
  CorrectorCell cell;
  cell.costParams.joint_limits.q_th = JointVector::Constant(1.2);
  auto corrector = cell.corrector();
  const Trajectory t = cell.initial();
  const double uNow = 0.45;
  const CorrectionResult& r = corrector->fullPass(t, uNow, cell.baseToObject, cell.q0, cell.cameraFrames);
  ASSERT_EQ(r.firstMovable, t.span(uNow) + 1);
  for (int i = 0; i < r.firstMovable; ++i) {
    EXPECT_EQ(r.twist[static_cast<std::size_t>(i)].linear, Vec3::Zero()) << i;
    EXPECT_EQ(r.twist[static_cast<std::size_t>(i)].angular, Vec3::Zero()) << i;
  }
  EXPECT_GT(r.magnitude, 0.0);
}

TEST(Corrector, WorkSpreadOverTicksGivesTheSamePassAfterItsTicks) {
  CorrectorCell cell;
  cell.costParams.joint_limits.q_th = JointVector::Constant(1.0);
  auto whole = cell.corrector();
  cell.correctorParams.samplesPerTick = 16;
  auto spread = cell.corrector();
  ASSERT_EQ(spread->ticksPerPass(), 4);
  const Trajectory t = cell.initial();
  const CorrectionResult& expected = whole->fullPass(t, 0.1, cell.baseToObject, cell.q0, cell.cameraFrames);
  for (int tick = 0; tick < 3; ++tick) {
    EXPECT_FALSE(spread->step(t, 0.1, cell.baseToObject, cell.q0, cell.cameraFrames));
    EXPECT_EQ(spread->result().pass, 0u);  // nothing published mid-pass
  }
  EXPECT_TRUE(spread->step(t, 0.1, cell.baseToObject, cell.q0, cell.cameraFrames));
  EXPECT_EQ(spread->result().integratedCost, expected.integratedCost);
  for (int i = 0; i < t.controlPointCount(); ++i) {
    EXPECT_EQ(spread->result().twist[static_cast<std::size_t>(i)].linear,
              expected.twist[static_cast<std::size_t>(i)].linear);
  }
}

/// A pass as its definition reads: sampleCost at each sample in path order (each seeded by
/// the one before), summed with the quadrature weights into the control points (eq. 10–12).
/// Everything but the last point, whose correction is further projected (finishPass).
struct ReferencePass {
  ControlPointTwists twist{};
  double integratedCost = 0.0;
  double maxCost = 0.0;
  int unreachableSamples = 0;
};

ReferencePass referencePass(const Corrector& c, const Trajectory& t, double uNow, const CorrectorCell& cell) {
  ReferencePass r;
  SampleGrid grid;
  anchoredSamples(uNow, c.parameters().samples, grid);
  const int firstMovable = t.span(uNow) + 1;
  JointVector seed = cell.q0;
  const Mat3 Rt = cell.baseToObject.R.transpose();
  for (int s = 0; s < grid.count; ++s) {
    TrajectorySample sample;
    t.sample(grid.u[static_cast<std::size_t>(s)], sample);
    Vec6 g;
    SampleWorkspace ws;
    const double H = c.model().sampleCost(cell.baseToObject * sample.pose, seed, cell.cameraFrames, g, ws);
    const bool outside = ws.unreachable;
    const double w = grid.weight[static_cast<std::size_t>(s)];
    r.integratedCost += w * H;
    r.maxCost = std::max(r.maxCost, H);
    r.unreachableSamples += outside ? 1 : 0;
    std::array<Vec3, kActivePoints> gth;
    sample.orientationSensitivity.transposeTimes(Rt * g.tail<3>(), gth);
    for (int k = 0; k < kActivePoints; ++k) {
      const int i = sample.firstIndex + k;
      if (i < firstMovable) continue;
      ControlPointTwist& tw = r.twist[static_cast<std::size_t>(i)];
      tw.linear -= c.parameters().gain * w * sample.positionWeight[static_cast<std::size_t>(k)] * (Rt * g.head<3>());
      tw.angular -= c.parameters().gain * w * gth[static_cast<std::size_t>(k)];
    }
  }
  return r;
}

// The pass solves its samples' IK four at a time along the path (solveIkOnBranchChain) and
// falls back one by one where the chain stops: the result must be the definition's, for
// trajectories in reach, reshaped at random, dragged out of reach and past the limits.
TEST(Corrector, APassIsItsSamplesCostsSummedInPathOrder) {
  CorrectorCell cell;
  cell.costParams.joint_limits.q_th = JointVector::Constant(1.0);
  cell.costParams.singularity.epsilon = 0.05;
  auto corrector = cell.corrector();
  std::mt19937_64 rng(57);
  const Trajectory base = cell.initial();
  int withUnreachable = 0;
  for (int n = 0; n < 40; ++n) {
    Trajectory t = n == 0 ? base : test::randomlyReshaped(base, 1, n % 4 == 0 ? 0.8 : 0.15, n % 3 == 0 ? 1.5 : 0.3, rng);
    const double uNow = n % 2 == 0 ? 0.0 : std::uniform_real_distribution<double>(0.0, 0.9)(rng);
    const ReferencePass expected = referencePass(*corrector, t, uNow, cell);
    const CorrectionResult& actual = corrector->fullPass(t, uNow, cell.baseToObject, cell.q0, cell.cameraFrames);
    withUnreachable += expected.unreachableSamples > 0 ? 1 : 0;
    ASSERT_EQ(actual.unreachableSamples, expected.unreachableSamples) << "n=" << n;
    const double scale = std::max(1.0, expected.integratedCost);
    EXPECT_NEAR(actual.integratedCost, expected.integratedCost, 1e-12 * scale) << "n=" << n;
    EXPECT_NEAR(actual.maxCost, expected.maxCost, 1e-12 * std::max(1.0, expected.maxCost)) << "n=" << n;
    for (int i = 0; i + 1 < t.controlPointCount(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double size = std::max(1.0, expected.twist[k].linear.norm() + expected.twist[k].angular.norm());
      EXPECT_LT((actual.twist[k].linear - expected.twist[k].linear).norm(), 1e-10 * size) << "n=" << n << " i=" << i;
      EXPECT_LT((actual.twist[k].angular - expected.twist[k].angular).norm(), 1e-10 * size) << "n=" << n << " i=" << i;
    }
  }
  EXPECT_GT(withUnreachable, 5);  // the one-by-one fallbacks were exercised
}

TEST(Corrector, APassDoesNotAllocate) {
  CorrectorCell cell;
  cell.costParams.joint_limits.q_th = JointVector::Constant(1.0);
  auto corrector = cell.corrector();
  const Trajectory t = cell.initial();
  test::NoAllocGuard guard;
  corrector->fullPass(t, 0.2, cell.baseToObject, cell.q0, cell.cameraFrames);
  corrector->step(t, 0.2, cell.baseToObject, cell.q0, cell.cameraFrames);
  EXPECT_EQ(guard.allocations(), 0u);
}

TEST(CorrectorParameters, ValidateNamesTheParameter) {
  CorrectorParameters p;
  EXPECT_EQ(p.validate(), "");
  p.samplesPerTick = 0;
  EXPECT_EQ(p.validate().rfind("samples_per_tick", 0), 0u);
  p = CorrectorParameters{};
  p.samples = 65;
  EXPECT_EQ(p.validate().rfind("samples", 0), 0u);
}

}  // namespace
}  // namespace isc
