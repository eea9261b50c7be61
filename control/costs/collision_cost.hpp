#pragma once
// H_C, the collision term added to eq. (18) (named in the paper's conclusions):
// a quadratic penalty on the signed distance of every shape pair that can collide.
#include <array>
#include <cstdint>
#include <string>

#include "control/costs/collision_shape.hpp"
#include "control/costs/convex_distance.hpp"
#include "control/costs/cost_value.hpp"
#include "control/parameters/parameter.hpp"
#include "control/robot/viper_kinematics.hpp"

namespace isc {

inline constexpr int kMaxCollisionShapes = 32;
inline constexpr int kMaxCollisionPairs = 32;

/// Indices into the shape table; `a` is always a gripper-arm shape (that moves with q).
struct ShapePair {
  int a = 0;
  int b = 0;
};

/// One GJK warm start per pair (see GjkWarmStart), owned by whoever evaluates H_C along
/// a sequence of nearby configurations (the corrector, sample after sample).
struct CollisionWarmStart {
  std::array<GjkWarmStart, kMaxCollisionPairs> pair{};
};

/// The camera arm's shapes placed in the gripper arm's base frame for one set of camera
/// frames (CollisionCost::placeObstacles): the corrector holds the camera arm fixed for
/// all the samples of a step, so they are placed once per step, not once per sample.
/// Indexed by CollisionCost's own numbering of the camera shapes that are in a pair.
struct PlacedObstacles {
  std::array<PlacedShape, kMaxCollisionShapes> camera;
};

/// The geometry, fixed at start-up.
struct CollisionScene {
  std::array<CollisionShape, kMaxCollisionShapes> shapes{};
  int shape_count = 0;

  /// Appends a shape and returns its index; throws std::invalid_argument naming "shapes"
  /// when the table is full.
  int add(const CollisionShape& shape);
};

struct CollisionCostParameters {
  double k_C = 100.0;    ///< scaling factor k_C (1/m²)
  double d_safe = 0.05;  ///< activation distance d_safe (m), > 0
  /// Camera arm base in the gripper arm's base frame (m): its link frames are given in its own base.
  Pose base_T_camera_base{};

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<CollisionCostParameters> parameters();
  std::string validate() const;
};

/// H_C(q) = k_C Σ_pairs (d_safe − d)² over pairs with d < d_safe, d the signed distance
/// (m, −penetration depth when overlapping). With n̂ the unit direction from the other
/// shape toward the gripper-arm shape (moving the latter along n̂ increases d),
///   ∂H_C/∂q = −2 k_C (d_safe − d) n̂ᵀ (J_p(q, p_a) − J_p(q, p_b)),
/// J_p the linear point Jacobian (pointJacobian) at the witness point on each shape; the
/// second term only when b is a gripper-arm shape too (the camera arm and the world do
/// not move with q). The witness points are unique for strictly convex pairs; for
/// parallel faces/edges any pair of closest points is taken and the gradient is one of
/// the subgradients. In penetration (cores overlapping) d and n̂ come from libccd's MPR,
/// an estimate of the minimal translation, so there the gradient is approximate.
class CollisionCost {
 public:
  /// Validates every shape and the parameters, and pairs every two shapes that can ever
  /// collide (see canCollide); throws std::invalid_argument naming the bad shape/parameter,
  /// or "pairs" when more than kMaxCollisionPairs pairs remain.
  CollisionCost(const CollisionScene& scene, const CollisionCostParameters& parameters);

  /// False for pairs whose distance never changes with q or that touch by construction:
  /// neither shape on a moving gripper-arm link (static–static, camera-arm–static,
  /// camera–camera, the gripper arm's fixed base), and two gripper-arm shapes on the same
  /// or adjacent bodies (|i − j| <= 1, the flange 7 counting as body 6 since it is bolted to
  /// link 6) — these share a joint and would always be "in contact".
  static bool canCollide(const CollisionShape& a, const CollisionShape& b) noexcept;

  /// H_C and ∂H_C/∂q. `gripper` are the gripper arm's frames at q, `camera` the camera
  /// arm's in its own base (held fixed during the evaluation). Writes each pair's
  /// separation to `separations` when given (index = pair index); pairs whose bounding
  /// spheres are d_safe or more apart get only that lower bound (Separation::exact false).
  /// `warm` (optional) starts each pair's GJK from the previous call's result.
  CostValue evaluate(const LinkFrames& gripper, const LinkFrames& camera,
                     std::array<Separation, kMaxCollisionPairs>* separations = nullptr,
                     CollisionWarmStart* warm = nullptr) const noexcept;
  /// The same with the camera arm's shapes already placed (placeObstacles): the same
  /// result bit for bit as evaluate(gripper, camera, ...) with the camera frames they
  /// were placed from.
  CostValue evaluate(const LinkFrames& gripper, const PlacedObstacles& obstacles,
                     std::array<Separation, kMaxCollisionPairs>* separations = nullptr,
                     CollisionWarmStart* warm = nullptr) const noexcept;
  /// Places the camera arm's shapes (those in a pair) for `camera`, its frames in its own base.
  void placeObstacles(const LinkFrames& camera, PlacedObstacles& out) const noexcept;

  int pairCount() const noexcept { return pair_count_; }
  const ShapePair& pair(int i) const noexcept { return pairs_[static_cast<std::size_t>(i)]; }
  const CollisionShape& shape(int i) const noexcept { return shapes_[static_cast<std::size_t>(i)]; }
  int shapeCount() const noexcept { return shape_count_; }
  const CollisionCostParameters& parameters() const noexcept { return p_; }

 private:
  std::array<CollisionShape, kMaxCollisionShapes> shapes_{};
  std::array<Vec3, kMaxCollisionShapes> bounding_centre_{};  ///< shape frame (m)
  std::array<double, kMaxCollisionShapes> bounding_radius_{};  ///< m
  int shape_count_ = 0;
  /// Which table holds a pair's second shape.
  enum class Table : std::uint8_t { kMoving, kCamera, kStatic };
  /// What evaluate needs of a pair, resolved at start-up.
  struct PairPlan {
    SeparationFunction separation;  ///< compiled for the pair's shape kinds
    double skip_distance2;          ///< (d_safe + both bounding radii)²: centres this far apart, no query
    std::uint8_t a_slot;            ///< a's slot in the moving table
    Table b_table;
    std::uint8_t b_slot;
    std::uint8_t a_joints;          ///< joints that move a (1..6)
    std::uint8_t b_joints;          ///< joints that move b; 0 when q does not move it
  };
  /// A table of shapes that evaluate places: the shape index of each slot.
  struct Slots {
    std::array<std::uint8_t, kMaxCollisionShapes> shape{};
    int count = 0;
  };

  void planPairs();
  void placeMoving(const LinkFrames& gripper, std::array<PlacedShape, kMaxCollisionShapes>& out) const noexcept;

  std::array<ShapePair, kMaxCollisionPairs> pairs_{};
  int pair_count_ = 0;
  CollisionCostParameters p_;
  std::array<PairPlan, kMaxCollisionPairs> plan_{};
  Slots moving_;   ///< gripper-arm shapes on links 1..7 that are in a pair: placed per evaluation
  Slots camera_;   ///< camera-arm shapes in a pair: placed per placeObstacles
  Slots static_;   ///< world shapes and the gripper arm's base in a pair: placed at start-up
  std::array<PlacedShape, kMaxCollisionShapes> placed_static_{};
};

}  // namespace isc
