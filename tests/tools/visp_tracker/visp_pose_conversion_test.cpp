// ViSP's poses ↔ the writer's record (tools/visp_tracker/visp_pose_conversion.hpp): the
// quaternion's order (ViSP x, y, z, w; the record w, x, y, z) and sign (qw >= 0), at
// qw < 0, at half turns (±π) and at identity, round trips exact to 1e-12.
#include <gtest/gtest.h>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpThetaUVector.h>

#include <cmath>
#include <random>

#include "tools/visp_tracker/visp_pose_conversion.hpp"

namespace isc::visp {
namespace {

double maxRotationDifference(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  double d = 0.0;
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 4; ++j) d = std::max(d, std::fabs(a[i][j] - b[i][j]));
  }
  return d;
}

void expectRecordEq(const isc_vision_pose& a, const isc_vision_pose& b, double tolerance) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.p[i], b.p[i], tolerance) << "p[" << i << "]";
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.q[i], b.q[i], tolerance) << "q[" << i << "]";
}

TEST(VispPoseConversion, GivenAViSPQuaternionWithNegativeWWhenConvertedThenTheRecordLeadsWithAPositiveW) {
  // ViSP's constructor takes x, y, z, w: this is w = -0.8 (normalised).
  const double n = std::sqrt(0.01 + 0.09 + 0.04 + 0.64);
  const vpQuaternionVector q(0.1 / n, -0.3 / n, 0.2 / n, -0.8 / n);
  const isc_vision_pose r = toRecord(vpTranslationVector(0.1, -0.2, 0.9), q);
  EXPECT_NEAR(r.q[0], 0.8 / n, 1e-15);  // w, negated with the rest: the same rotation
  EXPECT_NEAR(r.q[1], -0.1 / n, 1e-15);  // x
  EXPECT_NEAR(r.q[2], 0.3 / n, 1e-15);  // y
  EXPECT_NEAR(r.q[3], -0.2 / n, 1e-15);  // z
  EXPECT_EQ(r.p[2], 0.9);
  // The same rotation as ViSP's matrix of the original quaternion.
  const vpHomogeneousMatrix expected(vpTranslationVector(0.1, -0.2, 0.9), q);
  EXPECT_LT(maxRotationDifference(toHomogeneousMatrix(r), expected), 1e-15);
  // And the order really matters: the numbers as ViSP stores them are another rotation.
  isc_vision_pose wrongOrder = r;
  for (unsigned i = 0; i < 4; ++i) wrongOrder.q[i] = q[i];
  EXPECT_GT(maxRotationDifference(toHomogeneousMatrix(wrongOrder), expected), 0.5);
}

TEST(VispPoseConversion, GivenHalfTurnsWhenConvertedThenPlusAndMinusPiGiveOneRecordWithWZero) {
  for (const vpThetaUVector& tu : {vpThetaUVector(M_PI, 0, 0), vpThetaUVector(-M_PI, 0, 0), vpThetaUVector(0, M_PI, 0),
                                   vpThetaUVector(0, 0, -M_PI),
                                   vpThetaUVector(M_PI / std::sqrt(3.0), -M_PI / std::sqrt(3.0), M_PI / std::sqrt(3.0))}) {
    const vpHomogeneousMatrix M(vpTranslationVector(0.0, 0.0, 0.5), vpRotationMatrix(tu));
    const isc_vision_pose r = toRecord(M);
    EXPECT_NEAR(r.q[0], 0.0, 1e-15);
    EXPECT_GE(r.q[0], 0.0);
    // the largest vector component (the first of equals) is positive, the axis is the rotation's
    const double axis[3] = {tu[0] / M_PI, tu[1] / M_PI, tu[2] / M_PI};
    int largest = 0;
    for (int i = 1; i < 3; ++i) {
      if (std::fabs(axis[i]) > std::fabs(axis[largest]) + 1e-9) largest = i;
    }
    const double sign = axis[largest] > 0.0 ? 1.0 : -1.0;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.q[i + 1], sign * axis[i], 1e-12) << tu.t();
    EXPECT_LT(maxRotationDifference(toHomogeneousMatrix(r), M), 1e-12);
  }
  const isc_vision_pose plus = toRecord(vpHomogeneousMatrix(vpTranslationVector(), vpRotationMatrix(vpThetaUVector(M_PI, 0, 0))));
  const isc_vision_pose minus = toRecord(vpHomogeneousMatrix(vpTranslationVector(), vpRotationMatrix(vpThetaUVector(-M_PI, 0, 0))));
  expectRecordEq(plus, minus, 1e-15);
}

TEST(VispPoseConversion, GivenIdentityWhenConvertedThenTheRecordIsExactlyOneZeroZeroZero) {
  const isc_vision_pose r = toRecord(vpHomogeneousMatrix());
  EXPECT_EQ(r.q[0], 1.0);
  EXPECT_EQ(r.q[1], 0.0);
  EXPECT_EQ(r.q[2], 0.0);
  EXPECT_EQ(r.q[3], 0.0);
  EXPECT_EQ(r.p[0], 0.0);
  const vpQuaternionVector q = toQuaternionVector(r);
  EXPECT_EQ(q.w(), 1.0);
  EXPECT_EQ(q.x(), 0.0);
}

TEST(VispPoseConversion, GivenRandomPosesWhenRoundTrippedThroughViSPThenTheRecordComesBackTo1e12) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    double q[4] = {n(rng), n(rng), n(rng), n(rng)};
    if (k % 7 == 0) q[0] = 1e-9 * n(rng);  // near a half turn
    if (k % 11 == 0) q[0] = -std::fabs(q[0]);
    canonicalQuaternion(q);
    const isc_vision_pose record{{n(rng), n(rng), 1.0 + std::fabs(n(rng))}, {q[0], q[1], q[2], q[3]}};
    const isc_vision_pose back = toRecord(toHomogeneousMatrix(record));
    expectRecordEq(back, record, 1e-12);
    // via ViSP's quaternion type too, and via isc::Pose
    const isc_vision_pose viaQuaternion = toRecord(vpTranslationVector(record.p[0], record.p[1], record.p[2]),
                                                   toQuaternionVector(record));
    expectRecordEq(viaQuaternion, record, 1e-12);
    expectRecordEq(toRecord(toPose(toHomogeneousMatrix(record))), record, 1e-12);
    // ViSP's own quaternion of the matrix agrees with the record up to its sign
    const vpQuaternionVector visp(toHomogeneousMatrix(record).getRotationMatrix());
    const double s = visp.w() * record.q[0] + visp.x() * record.q[1] + visp.y() * record.q[2] + visp.z() * record.q[3];
    EXPECT_NEAR(std::fabs(s), 1.0, 1e-6) << "k = " << k;
    if (HasFailure()) return;
  }
}

}  // namespace
}  // namespace isc::visp
