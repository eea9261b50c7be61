#include "control/robot/manipulability.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "tests/support/test_data.hpp"

namespace isc {
namespace {

using test::randomWithinLimits;

class ManipulabilityTest : public ::testing::Test {
 protected:
  ViperModel model = test::viper850();
};

TEST_F(ManipulabilityTest, EqualsTheAbsoluteDeterminantOfTheFullJacobian) {
  std::mt19937_64 rng(31);
  for (int n = 0; n < 2000; ++n) {
    const JointVector q = randomWithinLimits(model.limits(), rng);
    const double det = flangeJacobian(model, q).determinant();  // Eigen's LU: independent path
    const Manipulability m = manipulability(model, q);
    EXPECT_NEAR(m.det, det, 1e-12 + 1e-10 * std::fabs(det));
    EXPECT_NEAR(m.w, std::fabs(det), 1e-12 + 1e-10 * std::fabs(det));
  }
}

TEST_F(ManipulabilityTest, GradientMatchesCentralDifferences) {
  std::mt19937_64 rng(32);
  constexpr double h = 1e-6;
  double worst = 0.0;
  int checked = 0;
  for (int n = 0; n < 3000; ++n) {
    const JointVector q = randomWithinLimits(model.limits(), rng);
    const Manipulability m = manipulability(model, q);
    if (m.w < 1e-4) continue;  // |det| has a kink at 0; FD across it means nothing
    for (int k = 0; k < 6; ++k) {
      JointVector qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const double fd = (manipulability(model, qp).w - manipulability(model, qm).w) / (2 * h);
      worst = std::max(worst, std::fabs(fd - m.gradient[k]));
    }
    ++checked;
  }
  EXPECT_GT(checked, 2000);
  EXPECT_LE(worst, 1e-8);
}

TEST_F(ManipulabilityTest, VanishesAtTheWristSingularityWithAFiniteGradient) {
  const JointVector q = (JointVector() << 0.3, -0.9, 2.0, 0.7, 0.0, -0.4).finished();
  const Manipulability m = manipulability(model, q);
  EXPECT_NEAR(m.w, 0.0, 1e-15);
  EXPECT_TRUE(m.gradient.allFinite());
  EXPECT_GT(std::fabs(m.gradient[4]), 1e-3);  // moving q5 leaves the singularity
}

}  // namespace
}  // namespace isc
