#include "control/costs/collision_cost.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "tests/support/test_scene.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/test_data.hpp"

namespace isc {
namespace {

using O = ShapeOwner;

Mat3 randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

Vec3 randomVec(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return {u(rng), u(rng), u(rng)};
}

// Independent of the production closed form: for each s the best t is a clamped projection,
// and the remaining distance is convex in s, so a long ternary search pins it down.
double segmentDistanceByTernarySearch(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const auto at = [&](double s) {
    const Vec3 x = p1 + s * (q1 - p1);
    const Vec3 d = q2 - p2;
    const double t = std::clamp((x - p2).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (x - (p2 + t * d)).norm();
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    (at(m1) < at(m2) ? hi : lo) = at(m1) < at(m2) ? m2 : m1;
  }
  return at(0.5 * (lo + hi));
}

TEST(ConvexDistance, CapsuleCapsuleMatchesAnIndependentSegmentDistance) {
  std::mt19937_64 rng(301);
  int apart = 0, overlapping = 0;
  for (int n = 0; n < 2000; ++n) {
    const Vec3 a0 = randomVec(rng, -0.3, 0.3), a1 = randomVec(rng, -0.3, 0.3);
    const Vec3 b0 = randomVec(rng, -0.3, 0.3), b1 = randomVec(rng, -0.3, 0.3);
    const double ra = std::uniform_real_distribution<double>(0.01, 0.08)(rng);
    const double rb = std::uniform_real_distribution<double>(0.01, 0.08)(rng);
    const CollisionShape A = CollisionShape::capsule(O::kGripperArm, 3, a0, a1, ra);
    const CollisionShape B = CollisionShape::capsule(O::kWorld, 0, b0, b1, rb);
    const double expected = segmentDistanceByTernarySearch(a0, a1, b0, b1) - ra - rb;
    const Separation s = separation(placeShape(A, Pose{}), placeShape(B, Pose{}));
    EXPECT_NEAR(s.distance, expected, 1e-9);
    // The same capsule as a 2-vertex hull with radius goes through GJK instead of the closed form.
    const Vec3 ends[2] = {a0, a1};
    CollisionShape Ah = CollisionShape::hull(O::kGripperArm, 3, Pose{}, ends, 2);
    Ah.radius = ra;
    const Separation g = separation(placeShape(Ah, Pose{}), placeShape(B, Pose{}));
    if (expected > 1e-6) {
      EXPECT_NEAR(g.distance, expected, 1e-9);
      EXPECT_NEAR((s.point_a - s.point_b).norm(), expected, 1e-9);
      EXPECT_NEAR((s.point_a - s.point_b).dot(s.normal), expected, 1e-9);  // normal points from b to a
      ++apart;
    } else {
      ++overlapping;
    }
  }
  EXPECT_GT(apart, 1000);
  EXPECT_GT(overlapping, 20);
}

TEST(ConvexDistance, SphereBoxAndHullDistancesMatchClosedForms) {
  std::mt19937_64 rng(302);
  const Vec3 h(0.1, 0.05, 0.2);
  const Vec3 cube[8] = {{-0.1, -0.05, -0.2}, {0.1, -0.05, -0.2}, {0.1, 0.05, -0.2}, {-0.1, 0.05, -0.2},
                        {-0.1, -0.05, 0.2},  {0.1, -0.05, 0.2},  {0.1, 0.05, 0.2},  {-0.1, 0.05, 0.2}};
  int checked = 0;
  for (int n = 0; n < 2000; ++n) {
    Pose T;
    T.R = randomRotation(rng);
    T.p = randomVec(rng, -0.2, 0.2);
    const CollisionShape box = CollisionShape::box(O::kWorld, 0, T, h);
    const CollisionShape hull = CollisionShape::hull(O::kWorld, 0, T, cube, 8);
    const Vec3 c = randomVec(rng, -0.6, 0.6);
    const double r = 0.03;
    const CollisionShape ball = CollisionShape::sphere(O::kGripperArm, 7, c, r);
    const Vec3 local = T.R.transpose() * (c - T.p);
    const Vec3 outside = (local.cwiseAbs() - h).cwiseMax(0.0);
    if (outside.norm() < 1e-3) continue;  // centre inside the box: penetration, tested below
    const double expected = outside.norm() - r;
    EXPECT_NEAR(separation(placeShape(ball, Pose{}), placeShape(box, Pose{})).distance, expected, 1e-9);
    EXPECT_NEAR(separation(placeShape(ball, Pose{}), placeShape(hull, Pose{})).distance, expected, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

// Vertices of a box or hull in the base frame, enumerated independently of the GJK code.
std::vector<Vec3> worldVertices(const CollisionShape& s) {
  std::vector<Vec3> v;
  if (s.kind == ShapeKind::kBox) {
    for (int c = 0; c < 8; ++c) {
      const Vec3 local((c & 1 ? 1 : -1) * s.half_extents.x(), (c & 2 ? 1 : -1) * s.half_extents.y(),
                       (c & 4 ? 1 : -1) * s.half_extents.z());
      v.push_back(s.placement * local);
    }
  } else {
    for (int i = 0; i < s.vertex_count; ++i) v.push_back(s.placement * s.vertices[static_cast<std::size_t>(i)]);
  }
  return v;
}

TEST(ConvexDistance, BoxAndHullDistancesCarryASeparatingPlaneCertificate) {
  // For apart shapes, n̂ must define a separating slab whose width equals the reported d:
  // min over a of n̂·x − max over b of n̂·x (from the vertices, a lower bound on the true
  // distance) equals |p_a − p_b| (an upper bound when the witnesses lie on the shapes), so d
  // is exact. Overlap claims on box pairs are checked against the separating-axis test.
  std::mt19937_64 rng(306);
  int apart = 0, overlap = 0;
  for (int n = 0; n < 4000; ++n) {
    const auto make = [&](int kind) {
      Pose T;
      T.R = randomRotation(rng);
      T.p = randomVec(rng, -0.15, 0.15);
      if (kind == 0) return CollisionShape::box(O::kWorld, 0, T, randomVec(rng, 0.01, 0.12));
      Vec3 pts[kMaxHullVertices];
      const int count = std::uniform_int_distribution<int>(4, kMaxHullVertices)(rng);
      for (int i = 0; i < count; ++i) pts[i] = randomVec(rng, -0.1, 0.1);
      return CollisionShape::hull(O::kWorld, 0, T, pts, count);
    };
    const CollisionShape A = make(n % 2), B = make((n / 2) % 2);
    const Separation s = separation(placeShape(A, Pose{}), placeShape(B, Pose{}));
    const std::vector<Vec3> va = worldVertices(A), vb = worldVertices(B);
    if (s.distance > 1e-9) {
      double min_a = 1e9, max_b = -1e9;
      for (const Vec3& x : va) min_a = std::min(min_a, s.normal.dot(x));
      for (const Vec3& x : vb) max_b = std::max(max_b, s.normal.dot(x));
      EXPECT_NEAR(min_a - max_b, s.distance, 1e-9) << n;
      EXPECT_NEAR(s.normal.dot(s.point_a), min_a, 1e-9) << n;  // witnesses on the supporting planes
      EXPECT_NEAR(s.normal.dot(s.point_b), max_b, 1e-9) << n;
      EXPECT_NEAR((s.point_a - s.point_b).norm(), s.distance, 1e-9) << n;
      if (A.kind == ShapeKind::kBox) {
        const Vec3 local = A.placement.R.transpose() * (s.point_a - A.placement.p);
        EXPECT_LE((local.cwiseAbs() - A.half_extents).maxCoeff(), 1e-9) << n;
      }
      ++apart;
    } else if (A.kind == ShapeKind::kBox && B.kind == ShapeKind::kBox) {
      std::vector<Vec3> axes;
      for (int i = 0; i < 3; ++i) {
        axes.push_back(A.placement.R.col(i));
        axes.push_back(B.placement.R.col(i));
        for (int j = 0; j < 3; ++j) axes.push_back(A.placement.R.col(i).cross(B.placement.R.col(j)));
      }
      double gap = -1e9;
      for (const Vec3& axis : axes) {
        if (axis.norm() < 1e-9) continue;
        const Vec3 u = axis.normalized();
        double lo_a = 1e9, hi_a = -1e9, lo_b = 1e9, hi_b = -1e9;
        for (const Vec3& x : va) lo_a = std::min(lo_a, u.dot(x)), hi_a = std::max(hi_a, u.dot(x));
        for (const Vec3& x : vb) lo_b = std::min(lo_b, u.dot(x)), hi_b = std::max(hi_b, u.dot(x));
        gap = std::max(gap, std::max(lo_a - hi_b, lo_b - hi_a));
      }
      EXPECT_LE(gap, 1e-9) << "overlap reported for separated boxes, case " << n;
      // MPR's depth is an upper bound on the minimal one, which SAT gives exactly.
      EXPECT_LE(-s.distance, 0.5) << n;
      ++overlap;
    }
  }
  EXPECT_GT(apart, 1500);
  EXPECT_GT(overlap, 100);
}

TEST(ConvexDistance, WarmStartedQueriesAgreeWithColdOnesAlongARandomWalk) {
  // GIVEN boxes, hulls and capsules moving in small random steps (as along the corrector's
  // samples), each pair queried warm (its last simplex) and cold
  std::mt19937_64 rng(307);
  std::normal_distribution<double> step(0.0, 0.004);
  int apart = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Vec3 pts[8];
    for (Vec3& x : pts) x = randomVec(rng, -0.06, 0.06);
    const CollisionShape shapes[3] = {
        CollisionShape::box(O::kWorld, 0, Pose{}, randomVec(rng, 0.02, 0.1)),
        CollisionShape::hull(O::kWorld, 0, Pose{}, pts, 8),
        CollisionShape::capsule(O::kWorld, 0, randomVec(rng, -0.1, 0.1), randomVec(rng, -0.1, 0.1), 0.02)};
    const CollisionShape& A = shapes[trial % 3];
    const CollisionShape& B = shapes[(trial / 3) % 2 == 0 ? (trial + 1) % 3 : trial % 2];
    Pose Ta, Tb;
    Ta.R = randomRotation(rng);
    Tb.R = randomRotation(rng);
    Tb.p = randomVec(rng, 0.15, 0.3);
    GjkWarmStart warm;
    for (int k = 0; k < 200; ++k) {
      Ta.p += Vec3(step(rng), step(rng), step(rng));
      Ta.R = Ta.R * Eigen::AngleAxisd(5 * step(rng), Vec3::UnitZ()).toRotationMatrix();
      const PlacedShape pa = placeShape(A, Ta), pb = placeShape(B, Tb);
      const Separation cold = separation(pa, pb);
      const Separation hot = separation(pa, pb, &warm);
      // THEN the distance is the same to GJK's tolerance, and so are the witnesses when unique
      EXPECT_NEAR(hot.distance, cold.distance, 1e-9) << trial << " " << k;
      if (cold.distance > 1e-6) {
        EXPECT_NEAR(hot.normal.dot(cold.normal), 1.0, 1e-6) << trial << " " << k;
        ++apart;
      }
    }
  }
  EXPECT_GT(apart, 5000);
}

TEST(ConvexDistance, AForeignOrStaleWarmStartOnlyCostsIterations) {
  // GIVEN a warm start holding ids a box or capsule does not have, or another pair's simplex
  const CollisionShape box = CollisionShape::box(O::kWorld, 0, Pose{}, Vec3(0.05, 0.05, 0.05));
  const CollisionShape cap = CollisionShape::capsule(O::kWorld, 0, Vec3(0.2, -0.1, 0.0), Vec3(0.2, 0.1, 0.0), 0.02);
  const PlacedShape pa = placeShape(box, Pose{}), pb = placeShape(cap, Pose{});
  const double expected = separation(pa, pb).distance;
  ASSERT_NEAR(expected, 0.2 - 0.05 - 0.02, 1e-12);
  GjkWarmStart foreign;
  foreign.count = 3;
  foreign.a = {200, 9, 3};
  foreign.b = {7, 1, 250};
  EXPECT_NEAR(separation(pa, pb, &foreign).distance, expected, 1e-12);
  GjkWarmStart stale;
  stale.count = 2;
  stale.a = {0, 1, 0};  // box corners on the far side
  stale.b = {0, 0, 0};
  EXPECT_NEAR(separation(pa, pb, &stale).distance, expected, 1e-12);
  // AND the warm start now holds the answer's own simplex
  EXPECT_GE(stale.count, 1);
}

// Independent of the production closed form: the squared distance from the segment's
// point at s to the box is convex in s, so a long ternary search pins it down.
double segmentBoxDistanceByTernarySearch(const Vec3& p, const Vec3& q, const Pose& T, const Vec3& h) {
  const auto at = [&](double s) {
    const Vec3 local = T.R.transpose() * (p + s * (q - p) - T.p);
    return (local - local.cwiseMax(-h).cwiseMin(h)).norm();
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    (at(m1) < at(m2) ? hi : lo) = at(m1) < at(m2) ? m2 : m1;
  }
  return std::min({at(0.5 * (lo + hi)), at(0.0), at(1.0)});
}

TEST(ConvexDistance, CapsuleBoxClosedFormMatchesGjkAndABruteForceSearch) {
  // GIVEN capsules and boxes at random poses, some segments parallel to a face or an edge
  // of the box, some touching it, some crossing it, some degenerate (a point)
  std::mt19937_64 rng(310);
  int apart = 0, parallel = 0, overlapping = 0;
  for (int n = 0; n < 6000; ++n) {
    Pose T;
    T.R = randomRotation(rng);
    T.p = randomVec(rng, -0.1, 0.1);
    const Vec3 h = randomVec(rng, 0.01, 0.12);
    Vec3 p = randomVec(rng, -0.3, 0.3), q = randomVec(rng, -0.3, 0.3);
    const int kind = n % 4;
    if (kind == 1) {  // parallel to a face: both ends at the same height above it
      const int axis = static_cast<int>(rng() % 3);
      Vec3 lp = T.R.transpose() * (p - T.p), lq = T.R.transpose() * (q - T.p);
      lq[axis] = lp[axis] = (rng() % 2 ? 1.0 : -1.0) * (h[axis] + std::uniform_real_distribution<double>(0.0, 0.1)(rng));
      p = T * lp;
      q = T * lq;
      ++parallel;
    } else if (kind == 2) {  // parallel to an edge
      const int axis = static_cast<int>(rng() % 3);
      Vec3 lp = T.R.transpose() * (p - T.p);
      Vec3 lq = lp;
      lq[axis] += std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
      p = T * lp;
      q = T * lq;
    } else if (kind == 3 && n % 8 == 3) {
      q = p;  // a point: sphere–box
    }
    const double r = std::uniform_real_distribution<double>(0.01, 0.05)(rng);
    const CollisionShape cap = CollisionShape::capsule(O::kGripperArm, 3, p, q, r);
    const CollisionShape box = CollisionShape::box(O::kWorld, 0, T, h);
    const PlacedShape pc = placeShape(cap, Pose{}), pb = placeShape(box, Pose{});
    // The same capsule as a 2-vertex hull goes through GJK.
    const Vec3 ends[2] = {p, q};
    CollisionShape hull = CollisionShape::hull(O::kGripperArm, 3, Pose{}, ends, 2);
    hull.radius = r;
    const PlacedShape ph = placeShape(hull, Pose{});
    const Separation s = separation(pc, pb);
    const Separation swapped = separation(pb, pc);
    const double expected = segmentBoxDistanceByTernarySearch(p, q, T, h) - r;
    if (expected > 1e-6) {
      // THEN the distance is the brute force's and GJK's, the witnesses lie on the
      // surfaces that far apart along the normal, and swapping the pair mirrors it
      EXPECT_NEAR(s.distance, expected, 1e-9) << n;
      EXPECT_NEAR(s.distance, separation(ph, pb).distance, 1e-9) << n;
      EXPECT_NEAR((s.point_a - s.point_b).norm(), s.distance, 1e-9) << n;
      EXPECT_NEAR((s.point_a - s.point_b).dot(s.normal), s.distance, 1e-9) << n;
      const Vec3 local = T.R.transpose() * (s.point_b - T.p);
      EXPECT_LE((local.cwiseAbs() - h).maxCoeff(), 1e-9) << n;
      EXPECT_NEAR(swapped.distance, s.distance, 1e-15) << n;
      EXPECT_NEAR((swapped.normal + s.normal).norm(), 0.0, 1e-12) << n;
      ++apart;
    } else if (expected + r == 0.0) {
      // AND crossing cores are overlapping (MPR), as through GJK
      EXPECT_LT(s.distance, 0.0) << n;
      EXPECT_LT(separation(ph, pb).distance, 0.0) << n;
      ++overlapping;
    }
  }
  EXPECT_GT(apart, 3000);
  EXPECT_GT(parallel, 1000);
  EXPECT_GT(overlapping, 100);
}

TEST(ConvexDistance, CapsuleBoxClosedFormWithExactlyAxisParallelSegments) {
  // GIVEN an axis-aligned box and segments with one or two direction components exactly
  // 0 (face crossings at ±inf, or 0/0 when an end lies on a face plane), ends on the
  // planes, on edges and corners of the box's extension
  const Vec3 h(0.04, 0.03, 0.05);
  const PlacedShape pb = placeShape(CollisionShape::box(O::kWorld, 0, Pose{}, h), Pose{});
  std::mt19937_64 rng(431);
  int checked = 0;
  for (int n = 0; n < 3000; ++n) {
    Vec3 p = randomVec(rng, -0.15, 0.15);
    for (int i = 0; i < 3; ++i) {
      if (rng() % 3 == 0) p[i] = (rng() % 2 ? 1.0 : -1.0) * h[i];  // on a face plane
    }
    Vec3 q = p;
    const int moving = 1 + static_cast<int>(rng() % 2);  // components of q − p that are nonzero
    for (int m = 0; m < moving; ++m) q[static_cast<int>(rng() % 3)] += std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
    Vec3 on_segment, on_box;
    closestPointsOfSegmentAndBox(p, q, pb, on_segment, on_box);
    const double expected = segmentBoxDistanceByTernarySearch(p, q, Pose{}, h);
    // THEN the distance is the brute force's, with finite witnesses on the box
    ASSERT_TRUE(on_segment.allFinite() && on_box.allFinite()) << n;
    EXPECT_NEAR((on_segment - on_box).norm(), expected, 1e-9) << n;
    EXPECT_LE((on_box.cwiseAbs() - h).maxCoeff(), 1e-15) << n;
    ++checked;
  }
  EXPECT_EQ(checked, 3000);
}

TEST(ConvexDistance, BoxPenetrationDepthAndDirectionFromLibccd) {
  // GIVEN two axis-aligned boxes overlapping 0.02 m along x (less than along y, z)
  const CollisionShape a = CollisionShape::box(O::kGripperArm, 7, Pose{}, Vec3(0.1, 0.1, 0.1));
  Pose T;
  T.p = Vec3(-0.18, 0.01, -0.02);
  const CollisionShape b = CollisionShape::box(O::kWorld, 0, T, Vec3(0.1, 0.1, 0.1));
  const Separation s = separation(placeShape(a, Pose{}), placeShape(b, Pose{}));
  // THEN d = −0.02 and moving a along +x separates them
  EXPECT_NEAR(s.distance, -0.02, 1e-6);
  EXPECT_NEAR(s.normal.x(), 1.0, 1e-6);
}

TEST(ConvexDistance, PenetrationQueriesStayWithinTheirSupportBudget) {
  // GIVEN random overlapping boxes and hulls (cores sunk into each other)
  std::mt19937_64 rng(308);
  int overlapping = 0;
  for (int n = 0; n < 500; ++n) {
    Pose Ta, Tb;
    Ta.R = randomRotation(rng);
    Tb.R = randomRotation(rng);
    Tb.p = randomVec(rng, -0.05, 0.05);
    Vec3 pts[8];
    for (Vec3& x : pts) x = randomVec(rng, -0.08, 0.08);
    const CollisionShape A = CollisionShape::box(O::kWorld, 0, Ta, randomVec(rng, 0.03, 0.1));
    const CollisionShape B = n % 2 ? CollisionShape::hull(O::kWorld, 0, Tb, pts, 8)
                                   : CollisionShape::box(O::kWorld, 0, Tb, randomVec(rng, 0.03, 0.1));
    const PlacedShape pa = placeShape(A, Pose{}), pb = placeShape(B, Pose{});
    const Separation bounded = penetration(pa, pb);
    const Separation unbounded = penetration(pa, pb, 1 << 30);
    // THEN the default budget never binds (same answer as without one) ...
    EXPECT_EQ(bounded.distance, unbounded.distance) << n;
    EXPECT_EQ(bounded.normal, unbounded.normal) << n;
    // ... and a query starved of support evaluations still ends, finite and overlapping
    const Separation starved = penetration(pa, pb, 3);
    EXPECT_TRUE(std::isfinite(starved.distance) && starved.normal.allFinite()) << n;
    EXPECT_LT(starved.distance, 0.0) << n;
    EXPECT_NEAR(starved.normal.norm(), 1.0, 1e-12) << n;
    overlapping += bounded.distance < 0.0 ? 1 : 0;
  }
  EXPECT_GT(overlapping, 400);
}

TEST(CollisionCost, StartUpPairsOnlyShapesThatCanCollide) {
  CollisionScene scene;
  for (int link = 0; link <= 7; ++link) {
    scene.add(CollisionShape::sphere(O::kGripperArm, link, Vec3::Zero(), 0.05));
  }
  scene.add(CollisionShape::sphere(O::kCameraArm, 3, Vec3::Zero(), 0.05));
  scene.add(CollisionShape::sphere(O::kCameraArm, 5, Vec3::Zero(), 0.05));
  scene.add(CollisionShape::box(O::kWorld, 0, Pose{}, Vec3::Constant(0.1)));
  scene.add(CollisionShape::box(O::kWorld, 0, Pose{}, Vec3::Constant(0.2)));
  int expected = 0;
  for (int i = 0; i < scene.shape_count; ++i) {
    for (int j = i + 1; j < scene.shape_count; ++j) {
      expected += CollisionCost::canCollide(scene.shapes[static_cast<std::size_t>(i)], scene.shapes[static_cast<std::size_t>(j)]);
    }
  }
  // Moving gripper bodies 1..6 (7 is body 6): non-adjacent pairs among them are
  // (1,3) (1,4) (1,5) (1,6) (1,7) (2,4) (2,5) (2,6) (2,7) (3,5) (3,6) (3,7) (4,6) (4,7) = 14;
  // the fixed base (link 0) with links 2..7 = 6 (a forearm can hit the base column);
  // 7 moving shapes × (2 camera + 2 world) = 28; base–world, base–camera, camera–world,
  // camera–camera and world–world: none. 48 > 32: refused at start-up.
  EXPECT_EQ(expected, 48);
  EXPECT_THROW(CollisionCost(scene, test::workCellParameters().collision), std::invalid_argument);
}

TEST(CollisionCost, ExclusionRulesAndCapacity) {
  const auto g = [](int link) { return CollisionShape::sphere(O::kGripperArm, link, Vec3::Zero(), 0.05); };
  const CollisionShape cam = CollisionShape::sphere(O::kCameraArm, 4, Vec3::Zero(), 0.05);
  const CollisionShape wall = CollisionShape::box(O::kWorld, 0, Pose{}, Vec3::Constant(0.1));
  for (int link = 1; link <= 6; ++link) EXPECT_FALSE(CollisionCost::canCollide(g(link), g(link + 1))) << link;
  EXPECT_FALSE(CollisionCost::canCollide(g(5), g(7)));  // the flange is bolted to link 6
  EXPECT_FALSE(CollisionCost::canCollide(g(0), g(1)));
  EXPECT_FALSE(CollisionCost::canCollide(g(0), wall));  // static–static
  EXPECT_FALSE(CollisionCost::canCollide(cam, wall));   // camera-arm–static
  EXPECT_FALSE(CollisionCost::canCollide(cam, cam));
  EXPECT_TRUE(CollisionCost::canCollide(g(1), g(3)));
  EXPECT_TRUE(CollisionCost::canCollide(g(7), wall));
  EXPECT_TRUE(CollisionCost::canCollide(cam, g(2)));

  // The work cell: 4 gripper shapes, table, camera forearm -> 12 pairs, none adjacent.
  const CollisionCost cell(test::workCell(), test::workCellParameters().collision);
  ASSERT_EQ(cell.pairCount(), 12);
  for (int k = 0; k < cell.pairCount(); ++k) {
    const CollisionShape& a = cell.shape(cell.pair(k).a);
    const CollisionShape& b = cell.shape(cell.pair(k).b);
    EXPECT_EQ(a.owner, O::kGripperArm);
    EXPECT_GE(a.link, 1);
    if (b.owner == O::kGripperArm) {
      EXPECT_GT(std::abs((a.link == 7 ? 6 : a.link) - (b.link == 7 ? 6 : b.link)), 1);
    }
  }

  // Too many pairs, and a bad shape, are refused at start-up by name.
  CollisionScene big;
  for (int link = 1; link <= 7; ++link) big.add(g(link));
  for (int i = 0; i < 5; ++i) big.add(wall);
  try {
    CollisionCost c(big, test::workCellParameters().collision);
    FAIL() << "accepted " << 14 + 35 << " pairs";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pairs"), std::string::npos);
  }
  CollisionScene bad;
  bad.add(CollisionShape::capsule(O::kGripperArm, 9, Vec3::Zero(), Vec3::UnitZ(), 0.05));
  EXPECT_THROW(CollisionCost(bad, test::workCellParameters().collision), std::invalid_argument);
}

class CollisionGradientTest : public ::testing::Test {
 protected:
  ViperModel model = test::viper850();
  CollisionCost cost{test::workCell(), test::workCellParameters().collision};
  LinkFrames camera = [this] {
    LinkFrames f;
    linkFrames(model, (JointVector() << 0.2, -1.2, 2.2, 0.0, 0.6, 0.0).finished(), f);
    return f;
  }();

  CostValue at(const JointVector& q, std::array<Separation, kMaxCollisionPairs>* seps = nullptr) const {
    LinkFrames f;
    linkFrames(model, q, f);
    return cost.evaluate(f, camera, seps);
  }
};

TEST_F(CollisionGradientTest, GradientMatchesCentralDifferencesAtRandomConfigurations) {
  std::mt19937_64 rng(303);
  const JointLimits& l = model.limits();
  int checked = 0, pairs_active = 0;
  for (int n = 0; n < 3000 && checked < 400; ++n) {
    JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(0.7 * l.lower[i], 0.7 * l.upper[i])(rng);
    std::array<Separation, kMaxCollisionPairs> seps;
    const CostValue c = at(q, &seps);
    if (c.H == 0.0) continue;
    // Penetration (MPR, approximate) and touching cores are outside this check.
    bool clean = true;
    int active = 0;
    for (int k = 0; k < cost.pairCount(); ++k) {
      clean = clean && seps[static_cast<std::size_t>(k)].distance > 1e-3;
      active += seps[static_cast<std::size_t>(k)].distance < 0.15;
    }
    if (!clean) continue;
    constexpr double h = 1e-6;
    const double tol = 1e-5 * (1.0 + c.gradient.cwiseAbs().maxCoeff());
    for (int k = 0; k < 6; ++k) {
      JointVector qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const double fd = (at(qp).H - at(qm).H) / (2 * h);
      EXPECT_NEAR(fd, c.gradient[k], tol) << "joint " << k << " H " << c.H;
    }
    ++checked;
    pairs_active += active;
  }
  EXPECT_GE(checked, 100);
  EXPECT_GT(pairs_active, checked);  // often more than one pair in the band
}

TEST_F(CollisionGradientTest, GradientOfAPairMatchesCentralDifferencesAtRandomRelativePoses) {
  // One gripper shape against one world obstacle of each kind, at random placements around
  // the flange: the pair's own gradient, with the witness points unique almost surely.
  std::mt19937_64 rng(304);
  const Vec3 tetra[5] = {{0.0, 0.0, 0.0}, {0.08, 0.0, 0.01}, {0.0, 0.07, -0.02}, {0.01, 0.02, 0.09}, {0.05, 0.05, 0.05}};
  int checked = 0;
  for (int n = 0; n < 600; ++n) {
    const JointVector q = (JointVector() << std::uniform_real_distribution<double>(-1, 1)(rng), -1.0, 2.0,
                           std::uniform_real_distribution<double>(-1, 1)(rng), 0.8,
                           std::uniform_real_distribution<double>(-1, 1)(rng))
                              .finished();
    LinkFrames f;
    linkFrames(model, q, f);
    Pose place;
    place.R = randomRotation(rng);
    place.p = f.flange().p + randomVec(rng, -0.3, 0.3);
    CollisionScene scene;
    const int kind = n % 3;
    Pose on_flange;
    on_flange.R = randomRotation(rng);
    if (kind == 0) scene.add(CollisionShape::box(O::kGripperArm, 7, on_flange, Vec3(0.04, 0.03, 0.05)));
    if (kind == 1) scene.add(CollisionShape::hull(O::kGripperArm, 7, on_flange, tetra, 5));
    if (kind == 2) scene.add(CollisionShape::capsule(O::kGripperArm, 6, Vec3::Zero(), Vec3(0.0, 0.0, 0.15), 0.04));
    if (n % 2 == 0) {
      scene.add(CollisionShape::box(O::kWorld, 0, place, Vec3(0.1, 0.05, 0.02)));
    } else {
      scene.add(CollisionShape::hull(O::kWorld, 0, place, tetra, 5));
    }
    CostParameters p = test::workCellParameters();
    p.collision.d_safe = 0.5;  // every placement active
    const CollisionCost pair(scene, p.collision);
    std::array<Separation, kMaxCollisionPairs> seps;
    const CostValue c = pair.evaluate(f, f, &seps);
    if (seps[0].distance < 1e-3) continue;
    constexpr double h = 1e-6;
    const double tol = 1e-5 * (1.0 + c.gradient.cwiseAbs().maxCoeff());
    for (int k = 0; k < 6; ++k) {
      JointVector qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      LinkFrames fp, fm;
      linkFrames(model, qp, fp);
      linkFrames(model, qm, fm);
      const double fd = (pair.evaluate(fp, f).H - pair.evaluate(fm, f).H) / (2 * h);
      EXPECT_NEAR(fd, c.gradient[k], tol) << "kind " << kind << " joint " << k;
    }
    ++checked;
  }
  EXPECT_GT(checked, 400);
}

TEST_F(CollisionGradientTest, SmallStepAgainstTheGradientLowersTheCostWhenApart) {
  std::mt19937_64 rng(305);
  const JointLimits& l = model.limits();
  int descents = 0;
  for (int n = 0; n < 3000; ++n) {
    JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(0.7 * l.lower[i], 0.7 * l.upper[i])(rng);
    std::array<Separation, kMaxCollisionPairs> seps;
    const CostValue c = at(q, &seps);
    if (c.H == 0.0 || c.gradient.norm() == 0.0) continue;
    // MPR's depth is an estimate along the centre-to-centre portal, not the minimal
    // translation, so in penetration the gradient is only a direction of escape.
    bool deep = false;
    for (int k = 0; k < cost.pairCount(); ++k) deep = deep || seps[static_cast<std::size_t>(k)].distance < 1e-3;
    if (deep) continue;
    const JointVector step = -1e-4 * c.gradient.normalized();
    EXPECT_LT(at(q + step).H, c.H);
    ++descents;
  }
  EXPECT_GT(descents, 200);
}

// Every pair recomputed from scratch: both shapes placed from the link frames by
// placeShape and measured by the generic separation(), cold. What the cost's start-up
// tables (static shapes placed once, obstacles once per step, per-pair kind dispatch,
// squared bounding-sphere skip) must reproduce.
struct ReferencePair {
  Separation sep;
  double bound;  // bounding-sphere lower bound (m)
};

ReferencePair referencePair(const CollisionCost& cost, int k, const LinkFrames& gripper, const LinkFrames& camera) {
  const auto place = [&](int i) {
    const CollisionShape& s = cost.shape(i);
    Pose owner{};
    const auto link = [](const LinkFrames& f, int l) { return l == 0 ? Pose{} : f.frame[static_cast<std::size_t>(l - 1)]; };
    if (s.owner == O::kGripperArm) owner = link(gripper, s.link);
    if (s.owner == O::kCameraArm) owner = cost.parameters().base_T_camera_base * link(camera, s.link);
    return placeShape(s, owner);
  };
  const PlacedShape a = place(cost.pair(k).a), b = place(cost.pair(k).b);
  return {separation(a, b), (a.centre - b.centre).norm() - a.bounding_radius - b.bounding_radius};
}

TEST_F(CollisionGradientTest, PlacedObstaclesAndStartUpTablesReproduceAPairByPairEvaluation) {
  // GIVEN random gripper and camera configurations, some pairs near, some far
  std::mt19937_64 rng(309);
  const JointLimits& l = model.limits();
  const auto randomQ = [&] {
    JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(0.7 * l.lower[i], 0.7 * l.upper[i])(rng);
    return q;
  };
  int exact = 0, far = 0;
  for (int n = 0; n < 500; ++n) {
    LinkFrames g, cam;
    linkFrames(model, randomQ(), g);
    linkFrames(model, randomQ(), cam);
    std::array<Separation, kMaxCollisionPairs> per_call, placed;
    const CostValue c1 = cost.evaluate(g, cam, &per_call);
    PlacedObstacles obstacles;
    cost.placeObstacles(cam, obstacles);
    const CostValue c2 = cost.evaluate(g, obstacles, &placed);
    // THEN obstacles placed once give the per-call result bit for bit
    EXPECT_EQ(c1.H, c2.H) << n;
    EXPECT_EQ(c1.gradient, c2.gradient) << n;
    // AND every pair matches its from-scratch evaluation: the same distance where exact,
    // the same lower bound (to rounding) where skipped, and a skip only when d_safe apart
    double H = 0.0;
    for (int k = 0; k < cost.pairCount(); ++k) {
      const Separation& s = placed[static_cast<std::size_t>(k)];
      EXPECT_EQ(s.distance, per_call[static_cast<std::size_t>(k)].distance) << n << " " << k;
      const ReferencePair ref = referencePair(cost, k, g, cam);
      if (s.exact) {
        EXPECT_EQ(s.distance, ref.sep.distance) << n << " " << k;
        EXPECT_EQ(s.normal, ref.sep.normal) << n << " " << k;
        EXPECT_LT(ref.bound, cost.parameters().d_safe + 1e-12) << n << " " << k;
        if (s.distance < cost.parameters().d_safe) {
          H += cost.parameters().k_C * (cost.parameters().d_safe - s.distance) * (cost.parameters().d_safe - s.distance);
        }
        ++exact;
      } else {
        EXPECT_NEAR(s.distance, ref.bound, 1e-12) << n << " " << k;
        EXPECT_GE(ref.bound, cost.parameters().d_safe - 1e-12) << n << " " << k;
        ++far;
      }
    }
    EXPECT_NEAR(c2.H, H, 1e-12 * (1.0 + H)) << n;
  }
  EXPECT_GT(exact, 1000);
  EXPECT_GT(far, 1000);
}

TEST_F(CollisionGradientTest, EvaluateDoesNotAllocateEvenInPenetration) {
  // Reaching down into the table: the gripper's box/hull sunk in it (libccd MPR) while other
  // polytope pairs are apart (GJK).
  const JointVector q = (JointVector() << 0.16, -0.08, 2.60, 0.35, 1.14, 0.22).finished();
  std::array<Separation, kMaxCollisionPairs> seps;
  LinkFrames f;
  linkFrames(model, q, f);
  std::size_t allocations = 0;
  CostValue c;
  {
    test::NoAllocGuard guard;
    c = cost.evaluate(f, camera, &seps);
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(c.H, 0.0);
  bool penetrating = false, gjk = false;
  for (int k = 0; k < cost.pairCount(); ++k) {
    const Separation& s = seps[static_cast<std::size_t>(k)];
    const auto polytope = [](const CollisionShape& x) {
      return x.kind == ShapeKind::kBox || x.kind == ShapeKind::kConvexHull;
    };
    penetrating = penetrating || s.distance < 0.0;
    gjk = gjk || (s.exact && s.distance > 0.0 &&
                  (polytope(cost.shape(cost.pair(k).a)) || polytope(cost.shape(cost.pair(k).b))));
  }
  EXPECT_TRUE(penetrating) << "this configuration must exercise libccd's MPR";
  EXPECT_TRUE(gjk) << "and GJK";
}

}  // namespace
}  // namespace isc
