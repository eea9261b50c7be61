#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include "control/robot/manipulability.hpp"
#include "control/robot/viper_ik.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/test_data.hpp"

namespace isc {
namespace {

using test::randomWithinLimits;

constexpr double kPi = std::numbers::pi;

double poseError(const Pose& a, const Pose& b) {
  return std::max((a.p - b.p).cwiseAbs().maxCoeff(), (a.R - b.R).cwiseAbs().maxCoeff());
}

/// Distance of q from the three singular sets (wrist, elbow, shoulder), each in its own unit.
struct SingularDistance {
  double wrist;     // |sin q5|
  double elbow;     // |sin(theta3 + beta)|
  double shoulder;  // m, wrist centre from the joint-1 axis
};

SingularDistance singularDistance(const ViperModel& m, const JointVector& q) {
  LinkFrames f;
  linkFrames(m, q, f);
  return {std::fabs(std::sin(q[4])), std::fabs(std::sin(q[2] + m.dh(2).theta_offset + m.forearmAngle())),
          f.frame[3].p.head<2>().norm()};
}

class ViperIk : public ::testing::Test {
 protected:
  ViperModel model = test::viper850();
};

TEST_F(ViperIk, EverySolutionReproducesThePoseAndRespectsLimits) {
  std::mt19937_64 rng(21);
  double worst = 0.0;
  int total = 0;
  for (int n = 0; n < 3000; ++n) {
    const JointVector q = randomWithinLimits(model.limits(), rng);
    const Pose T = flangePose(model, q);
    IkSolutions all;
    ASSERT_EQ(solveIkAll(model, T, q, all), IkStatus::kOk) << q.transpose();
    ASSERT_GE(all.count, 1);
    ASSERT_LE(all.count, 8);
    bool containsQ = false;
    for (int i = 0; i < all.count; ++i) {
      const JointVector& s = all.q[static_cast<std::size_t>(i)];
      EXPECT_TRUE(model.limits().contains(s)) << s.transpose();
      worst = std::max(worst, poseError(flangePose(model, s), T));
      containsQ = containsQ || (s - q).cwiseAbs().maxCoeff() < 1e-7;
    }
    total += all.count;
    EXPECT_TRUE(containsQ) << "q = " << q.transpose();
  }
  EXPECT_LE(worst, 1e-9);
  EXPECT_GT(total, 3000 * 2);  // most poses have several solutions
}

TEST_F(ViperIk, NearestFromASeedCloseByReturnsTheConfiguration) {
  std::mt19937_64 rng(22);
  std::uniform_int_distribution<int> sign(0, 1);
  int checked = 0;
  for (int n = 0; n < 3000; ++n) {
    const JointVector q = randomWithinLimits(model.limits(), rng);
    const SingularDistance s = singularDistance(model, q);
    // Within ~0.2 rad of a singular set two solutions are closer than the seed offset.
    if (s.wrist < 0.2 || s.elbow < 0.2 || s.shoulder < 0.1) continue;
    JointVector seed = q;
    for (int i = 0; i < 6; ++i) seed[i] += sign(rng) ? 0.05 : -0.05;
    JointVector out;
    ASSERT_EQ(solveIkNearest(model, flangePose(model, q), seed, out), IkStatus::kOk);
    EXPECT_LT((out - q).cwiseAbs().maxCoeff(), 1e-8) << "q = " << q.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST_F(ViperIk, NearestIsTheClosestOfAllSolutionsForAnyReference) {
  // solveIkNearest prunes branches; it must still agree with a full search.
  std::mt19937_64 rng(23);
  for (int n = 0; n < 3000; ++n) {
    const JointVector q = randomWithinLimits(model.limits(), rng);
    const JointVector reference = randomWithinLimits(model.limits(), rng);
    const Pose T = flangePose(model, q);
    IkSolutions all;
    ASSERT_EQ(solveIkAll(model, T, reference, all), IkStatus::kOk);
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < all.count; ++i) {
      best = std::min(best, (all.q[static_cast<std::size_t>(i)] - reference).squaredNorm());
    }
    JointVector out;
    ASSERT_EQ(solveIkNearest(model, T, reference, out), IkStatus::kOk);
    EXPECT_NEAR((out - reference).squaredNorm(), best, 1e-12);
  }
}

TEST_F(ViperIk, ContinuedStaysOnTheSeedsBranchAndAgreesWithNearestAwayFromSingularities) {
  std::mt19937_64 rng(24);
  int checked = 0;
  for (int n = 0; n < 3000; ++n) {
    const JointVector q = randomWithinLimits(model.limits(), rng);
    const Pose T = flangePose(model, q);
    JointVector seed = q + JointVector::Constant(0.03);
    JointVector continued, nearest;
    ASSERT_EQ(solveIkContinued(model, T, seed, continued), IkStatus::kOk);
    EXPECT_LE(poseError(flangePose(model, continued), T), 1e-9);
    EXPECT_TRUE(model.limits().contains(continued));
    const SingularDistance s = singularDistance(model, q);
    if (s.wrist < 0.2 || s.elbow < 0.2 || s.shoulder < 0.1) continue;
    ASSERT_EQ(solveIkNearest(model, T, seed, nearest), IkStatus::kOk);
    EXPECT_LT((continued - nearest).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((continued - q).cwiseAbs().maxCoeff(), 1e-8);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST_F(ViperIk, AtTheWristSingularityKeepsTheReferenceQ4) {
  const JointVector q = (JointVector() << 0.3, -0.9, 2.0, 0.7, 0.0, -0.4).finished();
  const Pose T = flangePose(model, q);
  // Any q4 works here, only q4 + q6 is fixed by the pose: the reference's q4 is kept.
  JointVector reference = q;
  reference[3] = -1.1;
  reference[5] = q[5] + (q[3] - reference[3]);
  JointVector out;
  ASSERT_EQ(solveIkNearest(model, T, reference, out), IkStatus::kOk);
  EXPECT_DOUBLE_EQ(out[3], -1.1);
  EXPECT_NEAR(out[4], 0.0, 1e-12);
  EXPECT_NEAR(out[3] + out[5], q[3] + q[5], 1e-9);
  EXPECT_LE(poseError(flangePose(model, out), T), 1e-9);
}

TEST_F(ViperIk, NearTheWristSingularityStaysExact) {
  for (const double q5 : {1e-4, 1e-6, 1e-8, -1e-7}) {
    const JointVector q = (JointVector() << 0.3, -0.9, 2.0, 0.7, q5, -0.4).finished();
    const Pose T = flangePose(model, q);
    IkSolutions all;
    ASSERT_EQ(solveIkAll(model, T, q, all), IkStatus::kOk);
    for (int i = 0; i < all.count; ++i) {
      EXPECT_LE(poseError(flangePose(model, all.q[static_cast<std::size_t>(i)]), T), 1e-9) << q5;
      EXPECT_TRUE(all.q[static_cast<std::size_t>(i)].allFinite());
    }
  }
}

TEST_F(ViperIk, AtAndNearTheElbowSingularity) {
  // theta3 + beta = 0: forearm in line with the upper arm (full stretch).
  const double q3 = -model.forearmAngle() - model.dh(2).theta_offset;
  for (const double eps : {0.0, 1e-9, 1e-5, -1e-5}) {
    JointVector q = (JointVector() << 0.2, -1.2, q3 + eps, 0.3, 0.8, 0.1).finished();
    const Pose T = flangePose(model, q);
    IkSolutions all;
    const IkStatus status = solveIkAll(model, T, q, all);
    ASSERT_EQ(status, IkStatus::kOk) << eps;
    for (int i = 0; i < all.count; ++i) {
      EXPECT_LE(poseError(flangePose(model, all.q[static_cast<std::size_t>(i)]), T), 1e-7) << eps;
    }
  }
  // Just beyond full stretch: out of reach, a status and no NaN.
  const Pose Tstretch = flangePose(model, (JointVector() << 0.2, -1.2, q3, 0.3, 0.8, 0.1).finished());
  Pose beyond = Tstretch;
  const Vec3 pw = Tstretch.p - model.flangeOffset() * Tstretch.R.col(2);
  const Vec3 shoulder(model.dh(0).a * std::cos(0.2), model.dh(0).a * std::sin(0.2), model.dh(0).d);
  beyond.p += (pw - shoulder).normalized() * 1e-4;
  IkSolutions none;
  EXPECT_EQ(solveIkAll(model, beyond, JointVector::Zero(), none), IkStatus::kUnreachable);
  EXPECT_EQ(none.count, 0);
}

TEST_F(ViperIk, AtTheShoulderSingularityKeepsTheReferenceQ1) {
  // Upper arm vertical (theta2 = -90 deg) and the forearm angled so that the wrist
  // centre lands on the joint-1 axis: X = a2 cos(theta2) + L cos(psi) = -a1.
  const double psi = -std::acos(-model.dh(0).a / model.forearmLength());
  const double theta2 = -kPi / 2;
  const double q3 = psi - theta2 - model.forearmAngle() - model.dh(2).theta_offset;
  const JointVector q = (JointVector() << 0.4, theta2, q3, 0.3, 0.8, 0.1).finished();
  LinkFrames frames;
  linkFrames(model, q, frames);
  ASSERT_LT(frames.frame[3].p.head<2>().norm(), 1e-12);
  ASSERT_TRUE(model.limits().contains(q));
  const Pose T = frames.flange();
  JointVector reference = q;
  IkSolutions all;
  ASSERT_EQ(solveIkAll(model, T, reference, all), IkStatus::kOk);
  for (int i = 0; i < all.count; ++i) {
    const JointVector& s = all.q[static_cast<std::size_t>(i)];
    EXPECT_LE(poseError(flangePose(model, s), T), 1e-9);
    EXPECT_NEAR(std::remainder(s[0] - 0.4, kPi), 0.0, 1e-12);
  }
  JointVector nearest;
  ASSERT_EQ(solveIkNearest(model, T, reference, nearest), IkStatus::kOk);
  EXPECT_NEAR(nearest[0], 0.4, 1e-12);
}

TEST_F(ViperIk, OutOfReachAndNonFinitePosesReturnAStatus) {
  Pose far;
  far.p = Vec3(2.0, 0.0, 0.3);
  JointVector out = JointVector::Constant(7.0);
  EXPECT_EQ(solveIkNearest(model, far, JointVector::Zero(), out), IkStatus::kUnreachable);
  EXPECT_EQ(out, JointVector::Constant(7.0));
  Pose bad;
  bad.p.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solveIkNearest(model, bad, JointVector::Zero(), out), IkStatus::kUnreachable);
  EXPECT_EQ(out, JointVector::Constant(7.0));
}

TEST_F(ViperIk, ReachableButBeyondTheLimitsReturnsAStatus) {
  ViperParameters narrow = model.parameters();
  narrow.limits.lower.setConstant(-0.1);
  narrow.limits.upper.setConstant(0.1);
  const ViperModel tight(narrow);
  const Pose T = flangePose(tight, JointVector::Constant(1.0));
  JointVector out;
  EXPECT_EQ(solveIkNearest(tight, T, JointVector::Zero(), out), IkStatus::kNoSolutionWithinLimits);
}

TEST_F(ViperIk, ShiftsJointsByTwoPiTowardsTheReference) {
  // Joint 6 spans +-360 deg: q6 and q6 - 2pi are both valid; the reference decides.
  const JointVector q = (JointVector() << 0.1, -1.0, 2.0, 0.2, 0.9, 1.0).finished();
  const Pose T = flangePose(model, q);
  JointVector reference = q;
  reference[5] = 1.0 - 2.0 * kPi + 0.01;
  JointVector out;
  ASSERT_EQ(solveIkNearest(model, T, reference, out), IkStatus::kOk);
  EXPECT_NEAR(out[5], 1.0 - 2.0 * kPi, 1e-9);
}

TEST_F(ViperIk, DoesNotAllocate) {
  const JointVector q = (JointVector() << 0.1, -1.0, 2.0, 0.2, 0.9, 1.0).finished();
  const Pose T = flangePose(model, q);
  JointVector out;
  IkSolutions all;
  test::NoAllocGuard guard;
  const IkStatus a = solveIkAll(model, T, q, all);
  const IkStatus b = solveIkNearest(model, T, q, out);
  const Manipulability m = manipulability(model, q);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(a, IkStatus::kOk);
  EXPECT_EQ(b, IkStatus::kOk);
  EXPECT_GT(m.w, 0.0);
}


// The corrector builds its link frames from the sines and cosines the on-branch IK found on
// the way (no second trigonometric batch): they must be those of the solution it returns,
// on the straight-line branch and on the search paths near singular sets alike.
TEST_F(ViperIk, OnBranchSinesAndCosinesAreThoseOfTheSolution) {
  std::mt19937_64 rng(26);
  int nearSingular = 0;
  for (int n = 0; n < 2000; ++n) {
    JointVector q = randomWithinLimits(model.limits(), rng);
    if (n % 4 == 0) q[4] = std::uniform_real_distribution<double>(-0.05, 0.05)(rng);  // near the wrist set
    if (n % 4 == 1) q[2] = -model.dh(2).theta_offset - model.forearmAngle() + 0.02;   // near the elbow set
    const Pose T = flangePose(model, q);
    const JointVector seed = q + JointVector::Constant(0.02);
    JointVector out;
    JointTrig trig;
    trig.s.fill(7.0);
    const IkStatus status = solveIkOnBranch(model, T, seed, out, trig);
    // The seed's branch told by its sines and cosines (the corrector's path) is the same.
    JointVector outGivenSeedTrig = JointVector::Constant(9.0);
    JointTrig unused;
    ASSERT_EQ(solveIkOnBranch(model, T, seed, jointTrig(model, seed), outGivenSeedTrig, unused), status);
    if (status != IkStatus::kOk) continue;
    EXPECT_LT((outGivenSeedTrig - out).cwiseAbs().maxCoeff(), 1e-12) << "n=" << n;
    const JointTrig expected = jointTrig(model, out);
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_NEAR(trig.s[i], expected.s[i], 1e-12) << "joint " << i << " n=" << n;
      EXPECT_NEAR(trig.c[i], expected.c[i], 1e-12) << "joint " << i << " n=" << n;
    }
    LinkFrames fromTrig, fromQ;
    linkFrames(model, trig, fromTrig);
    linkFrames(model, out, fromQ);
    for (std::size_t k = 0; k < 7; ++k) EXPECT_LE(poseError(fromTrig.frame[k], fromQ.frame[k]), 1e-12) << k;
    EXPECT_LE(poseError(fromTrig.flange(), T), 1e-9);
    nearSingular += singularDistance(model, out).wrist < 0.1 || singularDistance(model, out).elbow < 0.1 ? 1 : 0;
  }
  EXPECT_GT(nearSingular, 100);  // the search paths were exercised too
}

TEST_F(ViperIk, OnBranchAgreesWithContinuedWithinLimitsAndNeverJumpsBranch) {
  // A model whose wrist roll q4 is limited to ±1.6 rad: the flipped wrist (q4 ± pi) of a
  // pose with |q4| < 1 is then beyond the limits while q itself is within them.
  ViperParameters tight = model.parameters();
  tight.limits.lower[3] = -1.6;
  tight.limits.upper[3] = 1.6;
  const ViperModel m(tight);
  ViperParameters wide = model.parameters();
  wide.limits.lower.setConstant(-3.0 * std::numbers::pi + 1e-9);
  wide.limits.upper.setConstant(3.0 * std::numbers::pi - 1e-9);
  wide.limits.margin.setZero();
  const ViperModel relaxed(wide);
  std::mt19937_64 rng(25);
  int checked = 0;
  for (int n = 0; n < 3000; ++n) {
    JointVector q = randomWithinLimits(m.limits(), rng);
    q[3] = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    const SingularDistance s = singularDistance(m, q);
    if (s.wrist < 0.2 || s.elbow < 0.2 || s.shoulder < 0.1) continue;
    const Pose T = flangePose(m, q);
    // GIVEN a seed on q's branch: on-branch and continued both give q
    const JointVector seed = q + JointVector::Constant(0.03);
    JointVector onBranch, continued;
    ASSERT_EQ(solveIkOnBranch(m, T, seed, onBranch), IkStatus::kOk);
    ASSERT_EQ(solveIkContinued(m, T, seed, continued), IkStatus::kOk);
    EXPECT_LT((onBranch - q).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT((onBranch - continued).cwiseAbs().maxCoeff(), 1e-12);
    // GIVEN a seed on the flipped wrist, whose solution for T has q4 beyond ±1.6
    JointVector flipped = q;
    flipped[3] += flipped[3] > 0.0 ? -std::numbers::pi : std::numbers::pi;
    flipped[4] = -flipped[4];
    flipped[5] += flipped[5] > 0.0 ? -std::numbers::pi : std::numbers::pi;
    JointVector onFlip;
    ASSERT_EQ(solveIkOnBranch(relaxed, T, flipped, onFlip), IkStatus::kOk);
    EXPECT_LE(poseError(flangePose(relaxed, onFlip), T), 1e-9);
    EXPECT_GT(std::fabs(onFlip[3]), 2.0);
    // THEN on-branch reports the limit and leaves its output alone; continued jumps to
    // another branch within the limits
    JointVector untouched = JointVector::Constant(7.0);
    EXPECT_EQ(solveIkOnBranch(m, T, flipped, untouched), IkStatus::kNoSolutionWithinLimits);
    EXPECT_EQ(untouched, JointVector::Constant(7.0));
    ASSERT_EQ(solveIkContinued(m, T, flipped, continued), IkStatus::kOk);
    EXPECT_LE(poseError(flangePose(m, continued), T), 1e-9);
    EXPECT_TRUE(m.limits().contains(continued));
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

/// A path's IK one pose at a time (solveIkOnBranch from the last solution) and the same
/// through solveIkOnBranchChain, chaining on after each stop as the corrector does.
struct PathIk {
  std::vector<IkStatus> status;
  std::vector<JointVector> q;
  std::vector<JointTrig> trig;
  int stops = 0;
};

PathIk oneByOne(const ViperModel& m, const std::vector<Pose>& path, JointVector seed) {
  PathIk r;
  JointTrig seedTrig = jointTrig(m, seed);
  for (const Pose& T : path) {
    JointVector q = seed;
    JointTrig t = seedTrig;
    r.status.push_back(solveIkOnBranch(m, T, seed, seedTrig, q, t));
    if (r.status.back() == IkStatus::kOk) {
      seed = q;
      seedTrig = t;
    }
    r.q.push_back(seed);
    r.trig.push_back(seedTrig);
  }
  return r;
}

PathIk chained(const ViperModel& m, const std::vector<Pose>& path, JointVector seed) {
  PathIk r;
  JointTrig seedTrig = jointTrig(m, seed);
  const auto n = static_cast<int>(path.size());
  for (int k = 0; k < n;) {
    std::array<JointVector, kIkChainLength> q;
    std::array<JointTrig, kIkChainLength> t;
    const auto rest = static_cast<std::size_t>(n - k);
    const int solved = solveIkOnBranchChain(m, std::span<const Pose>(&path[static_cast<std::size_t>(k)], rest), seed,
                                            seedTrig, q, t);
    EXPECT_GE(solved, 0);
    EXPECT_LE(solved, std::min<int>(kIkChainLength, n - k));
    for (int c = 0; c < solved; ++c) {
      seed = q[static_cast<std::size_t>(c)];
      seedTrig = t[static_cast<std::size_t>(c)];
      r.status.push_back(IkStatus::kOk);
      r.q.push_back(seed);
      r.trig.push_back(seedTrig);
    }
    k += solved;
    if (solved == std::min<int>(kIkChainLength, n - k + solved)) continue;
    ++r.stops;
    JointVector one = seed;
    JointTrig oneTrig = seedTrig;
    r.status.push_back(solveIkOnBranch(m, path[static_cast<std::size_t>(k)], seed, seedTrig, one, oneTrig));
    if (r.status.back() == IkStatus::kOk) {
      seed = one;
      seedTrig = oneTrig;
    }
    r.q.push_back(seed);
    r.trig.push_back(seedTrig);
    ++k;
  }
  return r;
}

/// Random straight joint-space paths of 24 poses, some through the wrist and elbow singular
/// sets and past the limits of q4 (limited to ±1.6 rad), some with a non-finite pose, some
/// whose wrist centre jumps to the other side of the joint-1 axis (the shoulder's branch).
std::vector<Pose> randomPath(const ViperModel& m, std::mt19937_64& rng, int kind, JointVector& start) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  JointVector a = randomWithinLimits(m.limits(), rng);
  a[3] = 0.8 * u(rng);
  JointVector d;
  for (int i = 0; i < 6; ++i) d[i] = 0.04 * u(rng);
  if (kind == 1) d[4] = a[4] > 0.0 ? -std::fabs(a[4]) / 12.0 : std::fabs(a[4]) / 12.0;  // across q5 = 0
  if (kind == 2) a[2] = -m.dh(2).theta_offset - m.forearmAngle() + 0.3, d[2] = -0.03;  // across the elbow set
  if (kind == 3) d[3] = a[3] > 0.0 ? 0.08 : -0.08;                                        // past the q4 limit
  std::vector<Pose> path;
  for (int k = 0; k < 24; ++k) {
    JointVector q = a + (k + 1) * d;
    if (kind == 5 && k >= 9) q[0] += 2.5;  // the wrist centre swings past 90° in azimuth
    path.push_back(flangePose(m, q));
  }
  if (kind == 4) path[11].p.x() = std::numeric_limits<double>::quiet_NaN();
  start = a;
  return path;
}

TEST_F(ViperIk, AChainOfPosesSolvedInLanesIsThePathSolvedPoseByPose) {
  ViperParameters tight = model.parameters();
  tight.limits.lower[3] = -1.6;
  tight.limits.upper[3] = 1.6;
  const ViperModel m(tight);
  std::mt19937_64 rng(27);
  int stops = 0, smoothPaths = 0, smoothStops = 0, compared = 0, nearSingular = 0;
  for (int n = 0; n < 1800; ++n) {
    const int kind = n % 6;
    JointVector start;
    const std::vector<Pose> path = randomPath(m, rng, kind, start);
    const PathIk expected = oneByOne(m, path, start);
    const PathIk actual = chained(m, path, start);
    ASSERT_EQ(actual.status.size(), path.size());
    for (std::size_t k = 0; k < path.size(); ++k) {
      ASSERT_EQ(actual.status[k], expected.status[k]) << "n=" << n << " k=" << k;
      // The same arithmetic in lanes as alone: equal to rounding (FMA contraction may differ).
      // At a singular set (a lane may land on one: only the seed's distance is checked) the
      // joints are ill-conditioned and rounding grows; there both must give the pose.
      const SingularDistance sd = singularDistance(m, expected.q[k]);
      if (expected.status[k] == IkStatus::kOk && (sd.elbow < 1e-3 || sd.wrist < 1e-3)) {
        EXPECT_LE(poseError(flangePose(m, actual.q[k]), path[k]), 1e-12) << "n=" << n << " k=" << k;
        ++nearSingular;
      } else {
        EXPECT_LT((actual.q[k] - expected.q[k]).cwiseAbs().maxCoeff(), 1e-13) << "n=" << n << " k=" << k;
        for (std::size_t i = 0; i < 6; ++i) {
          EXPECT_NEAR(actual.trig[k].s[i], expected.trig[k].s[i], 1e-13);
          EXPECT_NEAR(actual.trig[k].c[i], expected.trig[k].c[i], 1e-13);
        }
      }
      ++compared;
    }
    stops += actual.stops;
    if (kind == 0) {
      // The seed too: pose 0's branch is told by it.
      const SingularDistance s0 = singularDistance(m, start);
      bool clear = s0.wrist > 0.15 && s0.elbow > 0.15 && s0.shoulder > 0.15;
      for (std::size_t k = 0; k < path.size(); ++k) {
        const SingularDistance s = singularDistance(m, expected.q[k]);
        clear = clear && s.wrist > 0.15 && s.elbow > 0.15 && s.shoulder > 0.15 && expected.status[k] == IkStatus::kOk;
      }
      // Away from the singular sets and the limits nothing is left to the one-by-one solve.
      if (clear) {
        ++smoothPaths;
        smoothStops += actual.stops;
      }
    }
  }
  EXPECT_GT(smoothPaths, 50);
  EXPECT_EQ(smoothStops, 0);
  EXPECT_GT(stops, 300);  // the stops (singular sets, limits, a NaN) were exercised
  EXPECT_EQ(compared, 1800 * 24);
  EXPECT_LT(nearSingular, compared / 20);  // the pose-only comparison stays the exception
}

TEST_F(ViperIk, AChainStopsAtANonFinitePoseAndSolvesNothingFromANonFiniteSeed) {
  const JointVector q = (model.limits().lower + model.limits().upper) / 2.0 + JointVector::Constant(0.3);
  std::array<Pose, 4> poses;
  for (int k = 0; k < 4; ++k) poses[static_cast<std::size_t>(k)] = flangePose(model, q + JointVector::Constant(0.01 * k));
  poses[2].R(1, 1) = std::numeric_limits<double>::infinity();
  std::array<JointVector, 4> out;
  std::array<JointTrig, 4> trig;
  EXPECT_EQ(solveIkOnBranchChain(model, poses, q, jointTrig(model, q), out, trig), 2);
  JointVector bad = q;
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solveIkOnBranchChain(model, poses, bad, jointTrig(model, q), out, trig), 0);
  EXPECT_EQ(solveIkOnBranchChain(model, std::span<const Pose>(), q, jointTrig(model, q), out, trig), 0);
}

}  // namespace
}  // namespace isc
