#pragma once
// Convex collision geometry for H_C: what the shapes are and what carries them.
// Every shape is a convex core (point, segment, box or hull) swept by a sphere of
// radius r, so a capsule is a segment core and a sphere a point core; distances are
// computed between cores and the radii subtracted.
#include <array>
#include <cstdint>
#include <string>

#include "control/math/types.hpp"

namespace isc {

/// Compile-time capacity of a convex hull's vertex list.
inline constexpr int kMaxHullVertices = 16;

enum class ShapeKind : std::uint8_t { kSphere, kCapsule, kBox, kConvexHull };

/// What a shape moves with.
enum class ShapeOwner : std::uint8_t {
  kGripperArm,  ///< a link of the gripper arm: H_C is a function of its q
  kCameraArm,   ///< a link of the camera arm: a moving obstacle, frames given per evaluation
  kWorld,       ///< static, in the gripper arm's base frame (table, waste containers, walls)
};

struct CollisionShape {
  ShapeKind kind = ShapeKind::kSphere;
  ShapeOwner owner = ShapeOwner::kWorld;
  /// For arm shapes: 0 = the arm's fixed base, 1..6 = link (DH frame) 1..6, 7 = flange/gripper.
  int link = 0;
  /// link_T_shape (or base_T_shape for kWorld); the geometry below is in the shape frame (m).
  Pose placement{};
  double radius = 0.0;               ///< sweep radius r (m): sphere/capsule radius, box/hull rounding
  Vec3 segment_a = Vec3::Zero();     ///< capsule segment end points (m)
  Vec3 segment_b = Vec3::Zero();
  Vec3 half_extents = Vec3::Zero();  ///< box, centred at the shape origin (m)
  std::array<Vec3, kMaxHullVertices> vertices{};  ///< hull vertices (m); the hull is their convex hull
  int vertex_count = 0;

  static CollisionShape sphere(ShapeOwner owner, int link, const Vec3& centre, double radius) noexcept;
  /// Segment a–b in the link (or base) frame, radius r (m).
  static CollisionShape capsule(ShapeOwner owner, int link, const Vec3& a, const Vec3& b, double radius) noexcept;
  static CollisionShape box(ShapeOwner owner, int link, const Pose& placement, const Vec3& half_extents) noexcept;
  /// The first `count` points of `points`; count is checked by validate(), not here.
  static CollisionShape hull(ShapeOwner owner, int link, const Pose& placement, const Vec3* points, int count) noexcept;

  /// Bounding sphere in the shape frame (m), radius included; the centre is inside the shape.
  Vec3 bounding_centre() const noexcept;
  double bounding_radius() const noexcept;

  /// Empty when usable; otherwise the bad field ("link", "radius", "half_extents",
  /// "vertex_count", "segment", "placement") and why.
  std::string validate() const;
};

}  // namespace isc
