#pragma once
// The autonomous corrector (Sect. III-C, eq. 8–12, as read in the notes): bends the part of
// the trajectory not yet travelled down the gradient of ∫_{u_now}^1 H(q(u)) du.
//
// For each of S samples u_s of [u_now, 1] (quadrature weights w_s):
//   q(u_s)  = IK(bT_o · oT_g(u_s) · gT_f), nearest solution continued from the previous
//             sample (the first seeded by the measured configuration);
//   g(u_s)  = gradient of H w.r.t. the gripper pose twist, J^-T ∇_q H through the flange
//             Jacobian with damped least squares near singularities, moved to the gripper
//             point and rotated into the object frame;
//   ẋ_A,i  = −k_A Σ_s w_s B_i(u_s) g_p(u_s)            (position control points)
//   ω_A,i  = −k_A Σ_s w_s (∂η/∂δθ_i)(u_s)^T g_θ(u_s)    (orientation control points)
// for the movable control points i > j(u_now). A pose out of reach, or reachable only
// outside the joint limits, gets a defined cost that pushes it back (see corrector.cpp);
// nothing here produces a NaN.
//
// Work spread: when S samples with every cost do not fit one tick, a pass covers
// samplesPerTick samples per tick over ceil(S / samplesPerTick) ticks, on a snapshot of
// the trajectory taken when the pass starts. The published correction is the last
// complete pass's: at most 2 ceil(S / samplesPerTick) − 1 ticks old (docs/corrector.md).
#include <array>
#include <cstdint>
#include <string>

#include "control/costs/cost_sum.hpp"
#include "control/math/types.hpp"
#include "control/parameters/parameter.hpp"
#include "control/robot/viper_ik.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "control/robot/viper_model.hpp"
#include "control/trajectory/sampling.hpp"
#include "control/trajectory/trajectory.hpp"
#include "control/trajectory/trajectory_editor.hpp"

namespace isc {

struct CorrectorParameters {
  int samples = 64;          ///< S, in [2, kMaxSamples]
  int samplesPerTick = 64;   ///< in [1, S]; S / samplesPerTick ticks per pass
  double gain = 1.0;         ///< k_A (m²/s per unit cost·m, i.e. the descent rate)
  double damping = 0.02;     ///< μ of the damped least squares, applied where w < dampingBand
  double dampingBand = 0.01; ///< m³: manipulability below which damping fades in
  double reachWeight = 100.0;  ///< k_R: cost per m² of wrist-centre excess beyond the reach
  double reachMargin = 1e-4;   ///< m: a projected pose stays this far inside the reach
  Pose flangeToGripper;      ///< fT_g: the gripper (TCP) frame in the flange frame

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<CorrectorParameters> parameters();
  /// Empty when valid, else "<name>: why".
  std::string validate() const;
};

/// What the operator's cue and the telemetry need from the last complete pass.
struct CorrectionResult {
  ControlPointTwists twist{};   ///< (ẋ_A,i, ω_A,i), object frame; zero for frozen points
  int firstMovable = 0;         ///< j + 1 at the pass's u_now: points below it are frozen
  double uStart = 0.0;          ///< u_now of the pass
  double integratedCost = 0.0;  ///< ∫_{u_now}^1 H du (H_traj)
  double maxCost = 0.0;         ///< max_s H(u_s)
  CostBreakdown atStart;        ///< the terms of H at the first sample (the current pose)
  int unreachableSamples = 0;   ///< samples out of reach or only reachable beyond limits
  std::uint64_t pass = 0;       ///< count of completed passes
  /// RMS over movable points of √(|ẋ_A,i|² + (|ω_A,i|·1 m)²) (m/s; rad/s counted as m/s at
  /// 1 m): the "size of the correction" compared with the hold threshold of motion along the
  /// trajectory.
  double magnitude = 0.0;
};

/// What a sample's cost needs besides its IK: the gripper point (base frame) and the reach
/// projection's excess and inward direction.
struct SampleReach {
  Vec3 gripperPoint;
  double excess;
  Vec3 inward;
};

/// sampleCost's workspace: what one sample's evaluation carries from call to call, and what
/// it reports besides H and the gradient. A fresh one starts cold (no warm start, no known
/// trig) and so gives the definition's result for any sample on its own.
struct SampleWorkspace {
  /// in/out, when warmStart: H_C's GJK warm starts, carried from sample to sample (they only
  /// save GJK iterations).
  bool warmStart = false;
  CollisionWarmStart warm{};
  /// in/out, when seedTrigKnown: jointTrig(seed) on entry, updated with seed (spares the IK
  /// evaluating it again).
  bool seedTrigKnown = false;
  JointTrig seedTrig{};
  CostBreakdown terms;       ///< out: the terms of H (zero where the IK failed)
  bool unreachable = false;  ///< out: out of reach, or reachable only beyond the limits
};

/// The corrector's constant model (Pinocchio's Model): the gripper arm, the same arm with
/// limits widened to ±3π for the IK of poses beyond the limits, the cost H, the parameters.
/// Built once from config; every function over it is const, so one model may serve a probe
/// and a running corrector alike.
class CorrectorModel {
 public:
  /// Throws std::invalid_argument (validate()'s message). Copies the model and cost.
  CorrectorModel(const ViperModel& gripperArm, const ConstraintCost& cost, const CorrectorParameters& parameters);

  /// The cost of one sample pose (what the integral adds up): H and the gradient w.r.t. the
  /// gripper pose twist (base frame, rows p then θ). seed is updated to q(u). The camera arm's
  /// shapes are placed from cameraFrames.
  double sampleCost(const Pose& baseToGripper, JointVector& seed, const LinkFrames& cameraFrames, Vec6& gradient,
                    SampleWorkspace& workspace) const noexcept;
  /// The same from a cold workspace, for callers that need only H and the gradient.
  double sampleCost(const Pose& baseToGripper, JointVector& seed, const LinkFrames& cameraFrames,
                    Vec6& gradient) const noexcept;

  const ViperModel& arm() const noexcept { return model_; }
  const ConstraintCost& cost() const noexcept { return cost_; }
  const CorrectorParameters& parameters() const noexcept { return p_; }

 private:
  friend class Corrector;  // the pass runs the same steps over its workspace's blocks

  /// The flange target of the gripper pose base · tool (gT_f applied), moved into the reach.
  void placeSample(const Pose& base, const Pose& tool, Pose& flange, SampleReach& out) const noexcept;
  /// The IK of a sample, on the seed's branch, else that branch beyond the limits (outside
  /// then true, as when the pose was out of reach: excess > 0).
  IkStatus solveSample(const Pose& flange, double excess, const JointVector& seed, const JointTrig& seedTrig,
                       JointVector& q, JointTrig& trig, bool& outside) const noexcept;
  /// H and its pose gradient at a solved sample: the camera arm's shapes from `obstacles`
  /// when given (placed once for a step), else placed from cameraFrames; `warm` and `terms`
  /// when given.
  double costAt(const SampleReach& reach, const JointVector& q, const JointTrig& trig, const LinkFrames& cameraFrames,
                const PlacedObstacles* obstacles, CollisionWarmStart* warm, Vec6& gradient,
                CostBreakdown* terms) const noexcept;

  ViperModel model_;
  ViperModel relaxed_;  ///< same geometry, limits ±3π: IK for poses beyond the limits
  ConstraintCost cost_;
  CorrectorParameters p_;
  Pose gripperToFlange_;
  /// gT_f is a pure offset (the usual TCP): the flange target is then one matrix-vector
  /// product per sample instead of a pose product, with the same result bit for bit.
  bool tcpIsOffset_ = false;
};

/// The corrector's workspace (Pinocchio's Data): the pass in progress, its scratch and the
/// published result, sized at compile time and allocated with the Corrector that holds it.
struct CorrectorWorkspace {
  Trajectory snapshot;  ///< the trajectory as it was when the pass started
  Pose baseToObject;
  SampleGrid grid;
  int next = 0;  ///< the next sample of the pass
  bool inPass = false;
  JointVector seed = JointVector::Zero();
  JointTrig seedTrig{};  ///< jointTrig(seed)
  CorrectionResult building;
  CorrectionResult result;
  CollisionWarmStart warm;  ///< from the previous sample (or pass): only saves GJK iterations
  /// The basis at every point k/(S-1) of the fixed grid (anchoredSamples), for
  /// gridBasisCount control points: those u never change, so a pass only evaluates the
  /// basis at u_now. Refilled when the trajectory's control-point count changes.
  std::array<SplineBasis, kMaxSamples> gridBasis{};
  int gridBasisCount = 0;
  /// The poses of the kIkChainLength samples a step works on at once, and their IK.
  struct Block {
    std::array<TrajectorySample, kIkChainLength> sample;
    std::array<Pose, kIkChainLength> flange;
    std::array<SampleReach, kIkChainLength> reach;
    // Their IK (solveBlock): q and trig where solved; outside as sampleCost reports it.
    std::array<JointVector, kIkChainLength> q;
    std::array<JointTrig, kIkChainLength> trig;
    std::array<bool, kIkChainLength> solved;
    std::array<bool, kIkChainLength> outside;
  };
  Block block;
  PlacedObstacles obstacles{};  ///< the camera arm's shapes for the current step (~20 KiB: not on the stack)
};

/// A constant model and the workspace it runs in: the pass spread over ticks (step) or run
/// at once (fullPass).
class Corrector {
 public:
  /// Throws std::invalid_argument (validate()'s message). Copies the model and cost.
  Corrector(const ViperModel& gripperArm, const ConstraintCost& cost, const CorrectorParameters& parameters);

  /// Advances the current pass by samplesPerTick samples (starting a new one on the
  /// trajectory as it is now when the previous one completed). baseToObject: bT_o;
  /// qMeasured: the gripper arm's measured joints; cameraFrames: the camera arm's link
  /// frames in the gripper arm's base frame (collision). Returns true when a pass
  /// completed in this call (result() changed).
  bool step(const Trajectory& trajectory, double uNow, const Pose& baseToObject, const JointVector& qMeasured,
            const LinkFrames& cameraFrames) noexcept;

  /// One complete pass at once, regardless of samplesPerTick (tests, benchmarks).
  const CorrectionResult& fullPass(const Trajectory& trajectory, double uNow, const Pose& baseToObject,
                                   const JointVector& qMeasured, const LinkFrames& cameraFrames) noexcept;

  const CorrectionResult& result() const noexcept { return ws_.result; }
  const CorrectorModel& model() const noexcept { return model_; }
  const CorrectorParameters& parameters() const noexcept { return model_.parameters(); }
  /// Ticks one pass takes.
  int ticksPerPass() const noexcept {
    const CorrectorParameters& p = model_.parameters();
    return (p.samples + p.samplesPerTick - 1) / p.samplesPerTick;
  }

 private:
  void beginPass(const Trajectory& trajectory, double uNow, const Pose& baseToObject, const JointVector& q) noexcept;
  void runSamples(int count, const LinkFrames& cameraFrames) noexcept;
  void finishPass() noexcept;
  /// The IK of the block's first n samples, in path order from the workspace's seed (which it
  /// advances).
  void solveBlock(int n) noexcept;
  /// Sample s's cost added to the pass being built (its IK already solved, or not: solved).
  void accumulate(int s, const TrajectorySample& sample, const SampleReach& reach, bool solved, bool outside,
                  const JointVector& q, const JointTrig& trig, const LinkFrames& cameraFrames) noexcept;

  const CorrectorModel model_;
  CorrectorWorkspace ws_;
};

}  // namespace isc
