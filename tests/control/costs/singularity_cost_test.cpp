#include "control/costs/singularity_cost.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "control/robot/manipulability.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/test_data.hpp"

namespace isc {
namespace {

class SingularityCostTest : public ::testing::Test {
 protected:
  ViperModel model = test::viper850();

  SingularityCostParameters params(SingularityBarrier b = SingularityBarrier::kInverseManipulability) const {
    SingularityCostParameters p;
    p.k_S = 1e-6;
    p.epsilon = 0.01;
    p.w_min = 1e-4;
    p.barrier = b;
    return p;
  }
  LinkFrames frames(const JointVector& q) const {
    LinkFrames f;
    linkFrames(model, q, f);
    return f;
  }
  double H(const SingularityCost& c, const JointVector& q) const { return c.evaluate(frames(q)).H; }
  // Random configuration with the wrist close to its singularity (q5 near 0), so w spans (0, 2ε).
  JointVector nearWristSingularity(std::mt19937_64& rng, double q5_span) const {
    const JointLimits& l = model.limits();
    JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(0.8 * l.lower[i], 0.8 * l.upper[i])(rng);
    q[4] = std::uniform_real_distribution<double>(-q5_span, q5_span)(rng);
    return q;
  }
  /// q5 on the path q(s) = (q0 with q5 = s), s in (0, 1), at which w = target (w grows with s there).
  double q5Where(JointVector q, double target) const {
    double lo = 1e-9, hi = 1.0;
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (lo + hi);
      q[4] = mid;
      (manipulability(model, q).w < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  const JointVector q0 = (JointVector() << 0.3, -0.9, 2.0, 0.7, 0.0, -0.4).finished();
};

TEST_F(SingularityCostTest, GradientMatchesCentralDifferencesNearSingularities) {
  const SingularityCost cost(params());
  std::mt19937_64 rng(202);
  int in_band = 0, in_floor = 0;
  for (int n = 0; n < 4000; ++n) {
    const JointVector q = nearWristSingularity(rng, 0.4);
    const Manipulability m = manipulability(model, q);
    if (m.w < 2e-5) continue;  // |det J| has its kink at w = 0: FD across it means nothing
    const CostValue c = cost.evaluate(frames(q));
    if (c.H > 0.0) (m.w < 1e-4 ? in_floor : in_band)++;
    // FD noise is (dH/dw) (rounding of w, ~1e-18 m^3) / h and truncation ~h^2 H''', both far
    // below 1e-5 of the largest gradient entry, which itself scales with dH/dw.
    const double h = 1e-6;
    const double tol = 1e-5 * c.gradient.cwiseAbs().maxCoeff() + 1e-6;
    for (int k = 0; k < 6; ++k) {
      JointVector qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const double fd = (H(cost, qp) - H(cost, qm)) / (2 * h);
      EXPECT_NEAR(fd, c.gradient[k], tol) << "w = " << m.w << " joint " << k;
    }
  }
  EXPECT_GT(in_band, 300);
  EXPECT_GT(in_floor, 5);
}

TEST_F(SingularityCostTest, ContinuouslyDifferentiableAtEpsilonAndAtTheFloor) {
  const SingularityCost cost(params());
  const double s_eps = q5Where(q0, 0.01);
  const double s_min = q5Where(q0, 1e-4);
  ASSERT_GT(s_eps, s_min);
  const auto at = [&](double s) {
    JointVector q = q0;
    q[4] = s;
    return cost.evaluate(frames(q));
  };
  // At w = ε: zero outside, and value and gradient go to zero from inside.
  const double d = 1e-7;
  EXPECT_EQ(at(s_eps + d).H, 0.0);
  EXPECT_LT(at(s_eps - d).H, 1e-15);
  EXPECT_LT(at(s_eps - d).gradient.norm(), 1e-4 * at(0.5 * s_eps).gradient.norm());
  // At w = w_min: the continuation matches value and gradient.
  const CostValue below = at(s_min - d), above = at(s_min + d);
  EXPECT_NEAR(below.H, above.H, 1e-4 * above.H);
  EXPECT_NEAR((below.gradient - above.gradient).norm(), 0.0, 1e-4 * above.gradient.norm());
}

TEST_F(SingularityCostTest, FiniteAtTheSingularityAndLargestThere) {
  const SingularityCost cost(params());
  const CostValue at0 = cost.evaluate(frames(q0));  // q5 = 0: w = 0 (manipulability_test)
  ASSERT_LT(manipulability(model, q0).w, 1e-12);
  EXPECT_TRUE(std::isfinite(at0.H));
  EXPECT_TRUE(at0.gradient.allFinite());
  JointVector q = q0;
  q[4] = q5Where(q0, 1e-4);
  EXPECT_GT(at0.H, cost.evaluate(frames(q)).H);
  // And the descent direction leaves the singularity: −dH/dq5 moves q5 away from 0 (q5 > 0 side).
  q[4] = 1e-3;
  EXPECT_LT(cost.evaluate(frames(q)).gradient[4], 0.0);
}

TEST_F(SingularityCostTest, PaperOptionReproducesInverseDeterminantAndItsDefects) {
  const SingularityCost cost(params(SingularityBarrier::kPaperInverseDeterminant));
  std::mt19937_64 rng(203);
  int positive = 0, negative = 0, off = 0;
  for (int n = 0; n < 3000; ++n) {
    const JointVector q = nearWristSingularity(rng, 0.4);
    const double det = jacobianDeterminant(frames(q));
    const CostValue c = cost.evaluate(frames(q));
    if (det > 0.01) {
      EXPECT_EQ(c.H, 0.0);
      ++off;
    } else if (std::fabs(det) >= 1e-4) {
      EXPECT_DOUBLE_EQ(c.H, 1e-6 / det);  // k_S / det(J), as printed
      (det > 0.0 ? positive : negative)++;
      if (det < 0.0) {
        EXPECT_LT(c.H, 0.0);  // defect 1: a reward for det < 0
      }
      const double h = 1e-6;
      const double tol = 1e-5 * c.gradient.cwiseAbs().maxCoeff() + 1e-6;
      for (int k = 0; k < 6; ++k) {
        JointVector qp = q, qm = q;
        qp[k] += h;
        qm[k] -= h;
        const double dp = jacobianDeterminant(frames(qp)), dm = jacobianDeterminant(frames(qm));
        if (std::fabs(dp) < 1e-4 || std::fabs(dm) < 1e-4 || dp > 0.01 || dm > 0.01) continue;
        const double fd = (H(cost, qp) - H(cost, qm)) / (2 * h);
        EXPECT_NEAR(fd, c.gradient[k], tol);
      }
    } else {
      EXPECT_TRUE(std::isfinite(c.H));
      EXPECT_LE(std::fabs(c.H), 1e-6 / 1e-4 + 1e-12);
    }
  }
  EXPECT_GT(positive, 100);
  EXPECT_GT(negative, 100);
  EXPECT_GT(off, 100);
  // Defect 2: a jump of k_S/eps at det = eps. |det| is even in q5 here (det B = sin q5 up to
  // sign), so det = +eps lies at q5 = s_eps or -s_eps, on the side where det > 0.
  const double s_eps = q5Where(q0, 0.01);
  JointVector q = q0;
  q[4] = 0.5 * s_eps;
  const double side = jacobianDeterminant(frames(q)) > 0.0 ? 1.0 : -1.0;
  q[4] = side * (s_eps - 1e-9);
  const double inside = cost.evaluate(frames(q)).H;
  q[4] = side * (s_eps + 1e-9);
  const double outside = cost.evaluate(frames(q)).H;
  ASSERT_GT(jacobianDeterminant(frames(q)), 0.0);
  EXPECT_NEAR(inside - outside, 1e-6 / 0.01, 1e-7);
}

TEST_F(SingularityCostTest, RejectsBadParametersByName) {
  SingularityCostParameters p = params();
  p.w_min = p.epsilon;
  try {
    SingularityCost c(p);
    FAIL() << "accepted w_min = epsilon";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("floor_m3"), std::string::npos);
  }
  p = params();
  p.epsilon = -1.0;
  EXPECT_NE(p.validate().find("epsilon"), std::string::npos);
}

TEST_F(SingularityCostTest, EvaluateDoesNotAllocate) {
  const SingularityCost cost(params());
  JointVector q = q0;
  q[4] = 0.01;
  const LinkFrames f = frames(q);
  test::NoAllocGuard guard;
  const CostValue c = cost.evaluate(f);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(c.H, 0.0);
}

}  // namespace
}  // namespace isc
