#pragma once
// Signed distance between two placed convex shapes, with witness points and the
// separating direction: what H_C and its gradient are made of.
//
// Separated cores: our own GJK distance (allocation-free, at most kGjkMaxIterations
// support evaluations per shape), or the closed form for segment/point cores
// (capsules, spheres), both exact to rounding. Overlapping cores (a box or hull sunk
// into another shape): libccd's MPR penetration depth, an estimate along the portal
// through the two centres rather than the minimal translation, so there d and n̂ are
// approximate and may jump between neighbouring poses. Debian's libccd 2.0 has no GJK
// distance query, and its EPA (ccdGJKPenetration) allocates its polytope on the heap,
// so neither is used from the 1 kHz loop.
#include <array>
#include <cstdint>

#include "control/costs/collision_shape.hpp"

namespace isc {

/// Upper bound on GJK iterations. For polytopes GJK terminates after finitely many
/// steps (in practice < 10 for boxes and 16-vertex hulls); the cap only makes the
/// worst case explicit, and on reaching it the current (over-estimated) distance is used.
inline constexpr int kGjkMaxIterations = 32;
/// ccd_t::max_iterations for libccd's MPR. libccd 2.0 applies it to the penetration
/// phase (findPenetr) only; its portal discovery and refinement loops have no counter.
inline constexpr unsigned long kMprMaxIterations = 64;
/// Support evaluations one penetration query may make (both shapes together). Each
/// iteration of every MPR loop makes two; past the budget the support map answers the
/// origin, which ends each loop at its next test (convex_distance.cpp), so a query costs
/// at most this many evaluations plus a few tests. It does not bind on random overlapping
/// boxes and hulls (tested: same answers as without a budget).
inline constexpr int kMprSupportBudget = 2 * (static_cast<int>(kMprMaxIterations) + 32);

/// A shape placed in the gripper arm's base frame. No default member initialisers: the
/// cost keeps tables of these (kMaxCollisionShapes per evaluation, one per obstacle) and
/// placeShapeInto sets every field. Self-contained (no pointer into the CollisionShape),
/// so a placed static shape can be kept with a copied cost.
struct PlacedShape {
  ShapeKind kind;
  Mat3 R;                ///< base_R_shape
  Vec3 p;                ///< base_p_shape (m)
  double radius;         ///< m
  Vec3 a;                ///< segment core end points in the base frame (m); a = b = p otherwise
  Vec3 b;
  Vec3 centre;           ///< centre of the bounding sphere, inside the shape (m); MPR's interior point
  double bounding_radius;  ///< the shape lies within this distance of `centre` (m)
  /// Box: the half-extent axes R h_i (base frame), what the support function tests.
  std::array<Vec3, 3> axis;
  Vec3 half_extents;     ///< box (m); zero otherwise
  /// The core's vertices in the base frame, indexed by the ids GJK uses (box corner bits,
  /// hull index): placed once per evaluation, so support and warm-start lookups are loads.
  std::array<Vec3, kMaxHullVertices> vertex;
  int vertex_count;
};

PlacedShape placeShape(const CollisionShape& shape, const Pose& base_T_owner) noexcept;
/// The same with the shape's bounding sphere (shape frame) computed once at start-up.
PlacedShape placeShape(const CollisionShape& shape, const Pose& base_T_owner, const Vec3& bounding_centre,
                       double bounding_radius) noexcept;
/// The same written in place: a table entry is filled where it lives, not copied into it.
void placeShapeInto(PlacedShape& out, const CollisionShape& shape, const Pose& base_T_owner,
                    const Vec3& bounding_centre, double bounding_radius) noexcept;

/// d(a, b) and its geometry. Convention: `normal` is the unit vector from b toward a,
/// i.e. the direction in which translating a increases d; point_a/point_b are the
/// witness points on the surfaces (base frame, m).
struct Separation {
  double distance = 0.0;  ///< m; > 0 apart, < 0 overlapping (−penetration depth)
  Vec3 normal = Vec3::UnitZ();
  Vec3 point_a = Vec3::Zero();
  Vec3 point_b = Vec3::Zero();
  /// False when only the bounding-sphere lower bound was computed (distance >= d_safe);
  /// normal and points are then meaningless.
  bool exact = true;
};

/// The final simplex of a pair's last GJK query, as vertex ids of each core (segment
/// end, box corner, hull vertex). A query started from it — the same vertices at the
/// shapes' new placements — usually only confirms it: along a sampled trajectory the
/// closest features rarely change between samples. Any content is safe: a stale or
/// foreign warm start only costs iterations (ids a shape lacks are ignored), and the
/// result is the same distance to within GJK's tolerance.
struct GjkWarmStart {
  std::uint8_t count = 0;  ///< 0: start cold
  std::array<std::uint8_t, 3> a{};
  std::array<std::uint8_t, 3> b{};
};

/// `warm` (optional) is read to start GJK and updated with its final simplex.
Separation separation(const PlacedShape& a, const PlacedShape& b, GjkWarmStart* warm = nullptr) noexcept;

/// separation() compiled for one pair of shape kinds: support maps and vertex lookups
/// without a switch on the kind in every call. What separation() itself dispatches to,
/// so both give the same result bit for bit.
using SeparationFunction = Separation (*)(const PlacedShape& a, const PlacedShape& b, GjkWarmStart* warm) noexcept;
SeparationFunction separationFunction(ShapeKind a, ShapeKind b) noexcept;

/// The overlapping cores' case of separation (libccd's MPR), exposed for tests of its
/// bound: a query that spends `supportBudget` ends with the fallback (the bounding spheres'
/// overlap as depth, along the centres' direction), finite whatever the geometry.
Separation penetration(const PlacedShape& a, const PlacedShape& b, int supportBudget = kMprSupportBudget) noexcept;

/// Closest points of segment p–q and a placed box's core (m): the closed form used for
/// capsule–box and sphere–box pairs. The squared distance from the segment's point at t
/// to the box is convex, C¹ and quadratic between the ≤ 6 values of t where the point
/// crosses a face plane, so its derivative, monotone, changes sign between two adjacent
/// such values and is linear there: the minimiser is that line's root. On a segment
/// parallel to a face any closest pair is taken.
void closestPointsOfSegmentAndBox(const Vec3& p, const Vec3& q, const PlacedShape& box, Vec3& on_segment,
                                  Vec3& on_box) noexcept;

/// Closest points of segments p1–q1 and p2–q2 (m): the closed form used for capsules
/// (Ericson, Real-Time Collision Detection, 5.1.9).
void closestPointsOfSegments(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, Vec3& c1,
                             Vec3& c2) noexcept;

}  // namespace isc
