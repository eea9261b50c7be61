#include "control/costs/collision_shape.hpp"

#include <algorithm>
#include <cmath>

namespace isc {

CollisionShape CollisionShape::sphere(ShapeOwner owner, int link, const Vec3& centre, double radius) noexcept {
  CollisionShape s;
  s.kind = ShapeKind::kSphere;
  s.owner = owner;
  s.link = link;
  s.placement.p = centre;
  s.radius = radius;
  return s;
}

CollisionShape CollisionShape::capsule(ShapeOwner owner, int link, const Vec3& a, const Vec3& b,
                                       double radius) noexcept {
  CollisionShape s;
  s.kind = ShapeKind::kCapsule;
  s.owner = owner;
  s.link = link;
  s.segment_a = a;
  s.segment_b = b;
  s.radius = radius;
  return s;
}

CollisionShape CollisionShape::box(ShapeOwner owner, int link, const Pose& placement,
                                   const Vec3& half_extents) noexcept {
  CollisionShape s;
  s.kind = ShapeKind::kBox;
  s.owner = owner;
  s.link = link;
  s.placement = placement;
  s.half_extents = half_extents;
  return s;
}

CollisionShape CollisionShape::hull(ShapeOwner owner, int link, const Pose& placement, const Vec3* points,
                                    int count) noexcept {
  CollisionShape s;
  s.kind = ShapeKind::kConvexHull;
  s.owner = owner;
  s.link = link;
  s.placement = placement;
  s.vertex_count = count;
  for (int i = 0; i < count && i < kMaxHullVertices; ++i) s.vertices[static_cast<std::size_t>(i)] = points[i];
  return s;
}

Vec3 CollisionShape::bounding_centre() const noexcept {
  switch (kind) {
    case ShapeKind::kCapsule:
      return 0.5 * (segment_a + segment_b);
    case ShapeKind::kConvexHull: {
      // The vertex mean lies inside the hull (a convex combination), as MPR needs.
      Vec3 mean = Vec3::Zero();
      for (int i = 0; i < vertex_count; ++i) mean += vertices[static_cast<std::size_t>(i)];
      return vertex_count > 0 ? Vec3(mean / static_cast<double>(vertex_count)) : mean;
    }
    default:
      return Vec3::Zero();
  }
}

double CollisionShape::bounding_radius() const noexcept {
  switch (kind) {
    case ShapeKind::kCapsule:
      return 0.5 * (segment_b - segment_a).norm() + radius;
    case ShapeKind::kBox:
      return half_extents.norm() + radius;
    case ShapeKind::kConvexHull: {
      const Vec3 c = bounding_centre();
      double r = 0.0;
      for (int i = 0; i < vertex_count; ++i) r = std::max(r, (vertices[static_cast<std::size_t>(i)] - c).norm());
      return r + radius;
    }
    default:
      return radius;
  }
}

std::string CollisionShape::validate() const {
  if (owner != ShapeOwner::kWorld && (link < 0 || link > 7)) return "link: must be 0..7 (7 = flange)";
  if (!std::isfinite(radius) || radius < 0.0) return "radius: must be finite and >= 0";
  if (!placement.R.allFinite() || !placement.p.allFinite() ||
      (placement.R.transpose() * placement.R - Mat3::Identity()).norm() > 1e-9 || placement.R.determinant() < 0.0) {
    return "placement: rotation must be finite and orthonormal, translation finite";
  }
  switch (kind) {
    case ShapeKind::kSphere:
      if (radius <= 0.0) return "radius: a sphere needs radius > 0";
      break;
    case ShapeKind::kCapsule:
      if (!segment_a.allFinite() || !segment_b.allFinite()) return "segment: end points must be finite";
      if (radius <= 0.0) return "radius: a capsule needs radius > 0";
      break;
    case ShapeKind::kBox:
      if (!half_extents.allFinite() || half_extents.minCoeff() <= 0.0) return "half_extents: must be finite and > 0";
      break;
    case ShapeKind::kConvexHull:
      if (vertex_count < 1 || vertex_count > kMaxHullVertices) return "vertex_count: must be 1..kMaxHullVertices (16)";
      for (int i = 0; i < vertex_count; ++i) {
        if (!vertices[static_cast<std::size_t>(i)].allFinite()) return "vertices: must be finite";
      }
      break;
  }
  return {};
}

}  // namespace isc
