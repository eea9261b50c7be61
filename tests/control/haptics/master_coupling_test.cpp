#include "control/haptics/master_coupling.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>

#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

TEST(MasterCoupling, CommandsAreEq14) {
  MasterCouplingParameters p;
  p.K_lambda = Vec3(2.0, 3.0, 4.0);
  p.k_u = 0.5;
  const MasterCoupling m(p);
  const MasterCommand c = m.command((MasterVector() << 0.1, -0.2, 0.3, 0.4).finished());
  EXPECT_DOUBLE_EQ(c.lambda.x(), 0.2);
  EXPECT_DOUBLE_EQ(c.lambda.y(), -0.6);
  EXPECT_DOUBLE_EQ(c.lambda.z(), 1.2);
  EXPECT_DOUBLE_EQ(c.lambda_u, 0.2);
  const MasterCommand bad = m.command(MasterVector::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(bad.lambda.isZero(0.0));
  EXPECT_EQ(bad.lambda_u, 0.0);
}

TEST(MasterCoupling, ForceIsEq17AndUnmodulatedItIsEq15) {
  const MasterCoupling m(MasterCouplingParameters{});
  const MasterCouplingParameters& p = m.parameters();
  const Vec3 f(1.5, -2.0, 0.7);
  const MasterVector psi = m.setPosition(f);
  EXPECT_EQ(psi[3], 0.0);  // no cue on the fourth DOF
  const MasterVector y = (MasterVector() << 0.01, 0.02, -0.01, 0.3).finished();
  const MasterVector yd = (MasterVector() << 0.1, -0.1, 0.05, 0.2).finished();
  const MasterVector tau = m.force(y, yd, psi);
  // −B ẏ − K y + f on the command DOFs, the centring spring alone on the fourth.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(tau[i], -p.B_M[i] * yd[i] - p.K_M[i] * y[i] + f[i], 1e-12);
  EXPECT_NEAR(tau[3], -p.B_M[3] * yd[3] - p.K_M[3] * y[3], 1e-12);
}

TEST(MasterCoupling, SaturatesToTheDeviceLimitsAndNeverReturnsNaN) {
  const MasterCoupling m(MasterCouplingParameters{});
  std::mt19937_64 rng(501);
  std::uniform_real_distribution<double> wide(-1e3, 1e3);
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int saturated = 0;
  for (int n = 0; n < 20000; ++n) {
    MasterVector y, yd, pb;
    for (int i = 0; i < 4; ++i) {
      y[i] = wide(rng) * 1e-3;
      yd[i] = wide(rng) * 1e-2;
      pb[i] = wide(rng) * 1e-3;
    }
    if (n % 7 == 0) y[n % 4] = n % 2 ? nan : inf;
    if (n % 11 == 0) pb[(n + 1) % 4] = -inf;
    if (n % 13 == 0) yd[(n + 2) % 4] = 1e308;  // finite, but −B ẏ overflows
    const MasterVector tau = m.force(y, yd, pb);
    ASSERT_TRUE(tau.allFinite());
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::fabs(tau[i]), 30.0);
    EXPECT_LE(std::fabs(tau[3]), 3.0);
    if (!y.allFinite() || !yd.allFinite() || !pb.allFinite()) {
      EXPECT_TRUE(tau.isZero(0.0));
    }
    saturated += tau.head<3>().cwiseAbs().maxCoeff() == 30.0;
  }
  EXPECT_GT(saturated, 1000);
  EXPECT_TRUE(m.setPosition(Vec3(nan, 0.0, 0.0)).isZero(0.0));
}

TEST(MasterCoupling, RejectsBadParametersByName) {
  MasterCouplingParameters p;
  p.B_M[2] = 0.0;
  try {
    MasterCoupling m(p);
    FAIL() << "accepted B_M = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("damping"), std::string::npos);
  }
  p = MasterCouplingParameters{};
  p.tau_max[3] = -1.0;
  EXPECT_NE(p.validate().find("max_force"), std::string::npos);
}

TEST(MasterCoupling, PerTickCallsDoNotAllocate) {
  const MasterCoupling m(MasterCouplingParameters{});
  const MasterVector y = MasterVector::Constant(0.01);
  test::NoAllocGuard guard;
  const MasterVector psi = m.setPosition(Vec3(1.0, 2.0, 3.0));
  const MasterVector tau = m.force(y, y, psi);
  const MasterCommand c = m.command(y);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_TRUE(tau.allFinite());
  EXPECT_TRUE(c.lambda.allFinite());
}

}  // namespace
}  // namespace isc
