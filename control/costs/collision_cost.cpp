#include "control/costs/collision_cost.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace isc {
namespace {

bool movesWithQ(const CollisionShape& s) noexcept { return s.owner == ShapeOwner::kGripperArm && s.link >= 1; }
int body(int link) noexcept { return link == 7 ? 6 : link; }
/// Joints that move a point of a gripper-arm link: 1..link (the flange, 7, moves with 6).
int movingJoints(int link) noexcept { return link > 6 ? 6 : link; }

const Pose& linkPose(const LinkFrames& frames, int link) noexcept {
  static const Pose kBase{};
  return link == 0 ? kBase : frames.frame[static_cast<std::size_t>(link - 1)];
}

}  // namespace

int CollisionScene::add(const CollisionShape& shape) {
  if (shape_count >= kMaxCollisionShapes) throw std::invalid_argument("shapes: more than kMaxCollisionShapes (32)");
  shapes[static_cast<std::size_t>(shape_count)] = shape;
  return shape_count++;
}

std::string CollisionCostParameters::validate() const {
  if (!std::isfinite(k_C) || k_C < 0.0) return "k_C: must be finite and >= 0";
  if (!std::isfinite(d_safe) || d_safe <= 0.0) return "d_safe: must be finite and > 0";
  const Mat3& R = base_T_camera_base.R;
  if (!R.allFinite() || !base_T_camera_base.p.allFinite() ||
      (R.transpose() * R - Mat3::Identity()).norm() > 1e-9 || R.determinant() < 0.0) {
    return "base_T_camera_base: rotation must be finite and orthonormal, translation finite";
  }
  return {};
}

bool CollisionCost::canCollide(const CollisionShape& a, const CollisionShape& b) noexcept {
  if (!movesWithQ(a) && !movesWithQ(b)) return false;
  if (a.owner == ShapeOwner::kGripperArm && b.owner == ShapeOwner::kGripperArm) {
    return std::abs(body(a.link) - body(b.link)) > 1;
  }
  return true;
}

CollisionCost::CollisionCost(const CollisionScene& scene, const CollisionCostParameters& parameters)
    : p_(parameters) {
  if (const std::string problem = p_.validate(); !problem.empty()) throw std::invalid_argument(problem);
  if (scene.shape_count < 0 || scene.shape_count > kMaxCollisionShapes) {
    throw std::invalid_argument("shape_count: must be 0..kMaxCollisionShapes (32)");
  }
  shape_count_ = scene.shape_count;
  for (int i = 0; i < shape_count_; ++i) {
    const CollisionShape& s = scene.shapes[static_cast<std::size_t>(i)];
    if (const std::string problem = s.validate(); !problem.empty()) {
      throw std::invalid_argument("shapes[" + std::to_string(i) + "]." + problem);
    }
    shapes_[static_cast<std::size_t>(i)] = s;
    bounding_centre_[static_cast<std::size_t>(i)] = s.bounding_centre();
    bounding_radius_[static_cast<std::size_t>(i)] = s.bounding_radius();
  }
  int eligible = 0;
  for (int i = 0; i < shape_count_; ++i) {
    for (int j = i + 1; j < shape_count_; ++j) {
      const CollisionShape& si = shapes_[static_cast<std::size_t>(i)];
      const CollisionShape& sj = shapes_[static_cast<std::size_t>(j)];
      if (!canCollide(si, sj)) continue;
      if (eligible < kMaxCollisionPairs) {
        // Put the shape that moves with q first: its witness point carries the gradient.
        pairs_[static_cast<std::size_t>(eligible)] = movesWithQ(si) ? ShapePair{i, j} : ShapePair{j, i};
      }
      ++eligible;
    }
  }
  if (eligible > kMaxCollisionPairs) {
    throw std::invalid_argument("pairs: " + std::to_string(eligible) +
                                " shape pairs can collide, more than kMaxCollisionPairs (32)");
  }
  pair_count_ = eligible;
}

CostValue CollisionCost::evaluate(const LinkFrames& gripper, const LinkFrames& camera,
                                  std::array<Separation, kMaxCollisionPairs>* separations,
                                  CollisionWarmStart* warm) const noexcept {
  CostValue c;
  if (pair_count_ == 0) return c;
  std::array<PlacedShape, kMaxCollisionShapes> placed;
  for (int i = 0; i < shape_count_; ++i) {
    const CollisionShape& s = shapes_[static_cast<std::size_t>(i)];
    Pose owner{};
    if (s.owner == ShapeOwner::kGripperArm) {
      owner = linkPose(gripper, s.link);
    } else if (s.owner == ShapeOwner::kCameraArm) {
      owner = p_.base_T_camera_base * linkPose(camera, s.link);
    }
    placed[static_cast<std::size_t>(i)] =
        placeShape(s, owner, bounding_centre_[static_cast<std::size_t>(i)], bounding_radius_[static_cast<std::size_t>(i)]);
  }
  // Per moving body (index = how many joints move it, 1..6): the total force of the
  // gradient on its witness points and that force's moment about the base origin.
  std::array<Vec3, 7> force;
  std::array<Vec3, 7> moment;
  for (std::size_t m = 0; m < force.size(); ++m) {
    force[m].setZero();
    moment[m].setZero();
  }
  bool active = false;
  for (int k = 0; k < pair_count_; ++k) {
    const ShapePair& pr = pairs_[static_cast<std::size_t>(k)];
    const PlacedShape& pa = placed[static_cast<std::size_t>(pr.a)];
    const PlacedShape& pb = placed[static_cast<std::size_t>(pr.b)];
    // Bounding spheres d_safe or more apart: no cost, and no distance query (most pairs,
    // most of the time). The worst case, every pair near, is what the benchmark measures.
    const double bound = (pa.centre - pb.centre).norm() - pa.bounding_radius - pb.bounding_radius;
    if (bound >= p_.d_safe) {
      if (separations != nullptr) {
        Separation far;
        far.distance = bound;
        far.exact = false;
        (*separations)[static_cast<std::size_t>(k)] = far;
      }
      continue;
    }
    const Separation sep = separation(pa, pb, warm != nullptr ? &warm->pair[static_cast<std::size_t>(k)] : nullptr);
    if (separations != nullptr) (*separations)[static_cast<std::size_t>(k)] = sep;
    if (!(sep.distance < p_.d_safe)) continue;
    const double e = p_.d_safe - sep.distance;
    c.H += p_.k_C * e * e;
    active = true;
    // ∂H/∂d = −2 k_C e: a force along n̂ on a's witness point (and its opposite on b's).
    const Vec3 F = (-2.0 * p_.k_C * e) * sep.normal;
    const auto ma = static_cast<std::size_t>(movingJoints(shapes_[static_cast<std::size_t>(pr.a)].link));
    force[ma] += F;
    moment[ma] += sep.point_a.cross(F);
    const CollisionShape& sb = shapes_[static_cast<std::size_t>(pr.b)];
    if (movesWithQ(sb)) {
      const auto mb = static_cast<std::size_t>(movingJoints(sb.link));
      force[mb] -= F;
      moment[mb] -= sep.point_b.cross(F);
    }
  }
  // J_pᵀF summed over every witness point, without one Jacobian per point: a force F at p
  // gives joint k (if it moves p) z_k · ((p − o_k) × F) = z_k · (p × F) + (o_k × z_k) · F,
  // so each body needs only its total force and moment about the base origin, and joint k
  // sees the sum over the bodies it carries.
  if (!active) return c;
  Vec3 Fc = Vec3::Zero();
  Vec3 Tc = Vec3::Zero();
  for (int k = 5; k >= 0; --k) {
    Fc += force[static_cast<std::size_t>(k + 1)];
    Tc += moment[static_cast<std::size_t>(k + 1)];
    const Vec3 z = gripper.jointAxis(k);
    c.gradient[k] = z.dot(Tc) + gripper.jointOrigin(k).cross(z).dot(Fc);
  }
  return c;
}

}  // namespace isc
