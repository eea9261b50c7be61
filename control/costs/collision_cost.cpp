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

ParameterList<CollisionCostParameters> CollisionCostParameters::parameters() {
  using P = CollisionCostParameters;
  static constexpr Parameter<P> kList[] = {
      {"weight", &P::k_C, "1/m²", Interval::closed(0.0, 1e9), 1.0, "k_C"},
      {"safe_distance_m", &P::d_safe, "m", Interval::closed(1e-4, 5.0), 1.0, "d_safe: the cost acts on pairs closer than this"},
  };
  return kList;
}

std::string CollisionCostParameters::validate() const {
  if (std::string why = checkRanges(*this, parameters()); !why.empty()) return why;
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
  planPairs();
}

void CollisionCost::planPairs() {
  // Each shape in a pair gets one slot in the table of what carries it.
  std::array<int, kMaxCollisionShapes> slot;
  slot.fill(-1);
  const auto slotOf = [&](int shape) {
    auto& s = slot[static_cast<std::size_t>(shape)];
    if (s < 0) {
      const CollisionShape& c = shapes_[static_cast<std::size_t>(shape)];
      Slots& t = movesWithQ(c) ? moving_ : c.owner == ShapeOwner::kCameraArm ? camera_ : static_;
      s = t.count++;
      t.shape[static_cast<std::size_t>(s)] = static_cast<std::uint8_t>(shape);
    }
    return static_cast<std::uint8_t>(s);
  };
  for (int k = 0; k < pair_count_; ++k) {
    const ShapePair& pr = pairs_[static_cast<std::size_t>(k)];
    const CollisionShape& a = shapes_[static_cast<std::size_t>(pr.a)];
    const CollisionShape& b = shapes_[static_cast<std::size_t>(pr.b)];
    PairPlan& plan = plan_[static_cast<std::size_t>(k)];
    plan.separation = separationFunction(a.kind, b.kind);
    const double reach =
        p_.d_safe + bounding_radius_[static_cast<std::size_t>(pr.a)] + bounding_radius_[static_cast<std::size_t>(pr.b)];
    plan.skip_distance2 = reach * reach;
    plan.a_slot = slotOf(pr.a);
    plan.b_slot = slotOf(pr.b);
    plan.b_table = movesWithQ(b) ? Table::kMoving : b.owner == ShapeOwner::kCameraArm ? Table::kCamera : Table::kStatic;
    plan.a_joints = static_cast<std::uint8_t>(movingJoints(a.link));
    plan.b_joints = movesWithQ(b) ? static_cast<std::uint8_t>(movingJoints(b.link)) : 0;
  }
  // World shapes and the gripper arm's base never move: placed once, here.
  for (int s = 0; s < static_.count; ++s) {
    const int i = static_.shape[static_cast<std::size_t>(s)];
    placeShapeInto(placed_static_[static_cast<std::size_t>(s)], shapes_[static_cast<std::size_t>(i)], Pose{},
                   bounding_centre_[static_cast<std::size_t>(i)], bounding_radius_[static_cast<std::size_t>(i)]);
  }
}

void CollisionCost::placeObstacles(const LinkFrames& camera, PlacedObstacles& out) const noexcept {
  for (int s = 0; s < camera_.count; ++s) {
    const auto i = static_cast<std::size_t>(camera_.shape[static_cast<std::size_t>(s)]);
    placeShapeInto(out.camera[static_cast<std::size_t>(s)], shapes_[i], p_.base_T_camera_base * linkPose(camera, shapes_[i].link),
                   bounding_centre_[i], bounding_radius_[i]);
  }
}

void CollisionCost::placeMoving(const LinkFrames& gripper,
                                std::array<PlacedShape, kMaxCollisionShapes>& out) const noexcept {
  for (int s = 0; s < moving_.count; ++s) {
    const auto i = static_cast<std::size_t>(moving_.shape[static_cast<std::size_t>(s)]);
    placeShapeInto(out[static_cast<std::size_t>(s)], shapes_[i], linkPose(gripper, shapes_[i].link), bounding_centre_[i],
                   bounding_radius_[i]);
  }
}

CostValue CollisionCost::evaluate(const LinkFrames& gripper, const LinkFrames& camera,
                                  std::array<Separation, kMaxCollisionPairs>* separations,
                                  CollisionWarmStart* warm) const noexcept {
  if (pair_count_ == 0) return CostValue{};
  PlacedObstacles obstacles;
  placeObstacles(camera, obstacles);
  return evaluate(gripper, obstacles, separations, warm);
}

CostValue CollisionCost::evaluate(const LinkFrames& gripper, const PlacedObstacles& obstacles,
                                  std::array<Separation, kMaxCollisionPairs>* separations,
                                  CollisionWarmStart* warm) const noexcept {
  CostValue c;
  if (pair_count_ == 0) return c;
  std::array<PlacedShape, kMaxCollisionShapes> moving;
  placeMoving(gripper, moving);
  const std::array<const PlacedShape*, 3> table = {moving.data(), obstacles.camera.data(), placed_static_.data()};
  // Per moving body (index = how many joints move it, 1..6; 0 collects the forces on
  // shapes q does not move, which no joint sees): the total force of the gradient on its
  // witness points and that force's moment about the base origin.
  std::array<Vec3, 7> force;
  std::array<Vec3, 7> moment;
  for (std::size_t m = 0; m < force.size(); ++m) {
    force[m].setZero();
    moment[m].setZero();
  }
  bool active = false;
  for (int k = 0; k < pair_count_; ++k) {
    const PairPlan& plan = plan_[static_cast<std::size_t>(k)];
    const PlacedShape& pa = moving[plan.a_slot];
    const PlacedShape& pb = table[static_cast<std::size_t>(plan.b_table)][plan.b_slot];
    // Bounding spheres d_safe or more apart: no cost, and no distance query (most pairs,
    // most of the time). Compared squared, so the common case needs no sqrt. The worst
    // case, every pair near, is what the benchmark measures.
    const double centres2 = (pa.centre - pb.centre).squaredNorm();
    if (centres2 >= plan.skip_distance2) {
      if (separations != nullptr) {
        Separation far;
        far.distance = std::sqrt(centres2) - pa.bounding_radius - pb.bounding_radius;
        far.exact = false;
        (*separations)[static_cast<std::size_t>(k)] = far;
      }
      continue;
    }
    const Separation sep = plan.separation(pa, pb, warm != nullptr ? &warm->pair[static_cast<std::size_t>(k)] : nullptr);
    if (separations != nullptr) (*separations)[static_cast<std::size_t>(k)] = sep;
    if (!(sep.distance < p_.d_safe)) continue;
    const double e = p_.d_safe - sep.distance;
    c.H += p_.k_C * e * e;
    active = true;
    // ∂H/∂d = −2 k_C e: a force along n̂ on a's witness point (and its opposite on b's).
    const Vec3 F = (-2.0 * p_.k_C * e) * sep.normal;
    force[plan.a_joints] += F;
    moment[plan.a_joints] += sep.point_a.cross(F);
    force[plan.b_joints] -= F;
    moment[plan.b_joints] -= sep.point_b.cross(F);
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
