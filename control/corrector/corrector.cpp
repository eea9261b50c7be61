#include "control/corrector/corrector.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "control/robot/reach.hpp"
#include "control/robot/viper_ik.hpp"
#include "control/robot/wrist_jacobian.hpp"
#include "control/trajectory/motion_directions.hpp"

namespace isc {
namespace {

ViperModel relaxedLimits(const ViperModel& model) {
  ViperParameters p = model.parameters();
  // Just inside ±3π, the widest range ViperModel accepts: every IK branch then has a value.
  p.limits.lower.setConstant(-3.0 * std::numbers::pi + 1e-9);
  p.limits.upper.setConstant(3.0 * std::numbers::pi - 1e-9);
  p.limits.margin.setZero();
  return ViperModel(p);
}

const CorrectorParameters& checked(const CorrectorParameters& p) {
  const std::string why = p.validate();
  if (!why.empty()) throw std::invalid_argument("corrector." + why);
  return p;
}

}  // namespace

std::string CorrectorParameters::validate() const {
  if (samples < 2 || samples > kMaxSamples) return "samples: must be in [2, " + std::to_string(kMaxSamples) + "]";
  if (samplesPerTick < 1 || samplesPerTick > samples) return "samples_per_tick: must be in [1, samples]";
  if (!(gain >= 0.0 && gain < 1e6)) return "gain: must be in [0, 1e6)";
  if (!(damping >= 0.0 && damping < 1.0)) return "damping: must be in [0, 1)";
  if (!(dampingBand > 0.0 && dampingBand < 1.0)) return "damping_band: must be in (0, 1) m^3";
  if (!(reachWeight > 0.0 && reachWeight < 1e9)) return "reach_weight: must be in (0, 1e9)";
  if (!(reachMargin > 0.0 && reachMargin < 0.1)) return "reach_margin: must be in (0, 0.1) m";
  if (!flangeToGripper.R.allFinite() || !flangeToGripper.p.allFinite() ||
      !(flangeToGripper.R.transpose() * flangeToGripper.R).isApprox(Mat3::Identity(), 1e-9)) {
    return "flange_to_gripper: must be a finite rigid transform";
  }
  return "";
}

Corrector::Corrector(const ViperModel& gripperArm, const ConstraintCost& cost, const CorrectorParameters& parameters)
    : model_(gripperArm),
      relaxed_(relaxedLimits(gripperArm)),
      cost_(cost),
      p_(checked(parameters)),
      gripperToFlange_(parameters.flangeToGripper.inverse()),
      tcpIsOffset_(gripperToFlange_.R == Mat3::Identity()) {}

void Corrector::placeSample(const Pose& base, const Pose& tool, Pose& flange, SampleReach& out) const noexcept {
  // base · tool (the gripper pose) · gT_f formed in place, not returned by value and copied
  // along (docs/timing.md, "Store forwarding").
  out.gripperPoint.noalias() = base.R * tool.p;
  out.gripperPoint += base.p;
  if (tcpIsOffset_) {
    // A pure-offset TCP: the gripper's rotation is the flange's.
    flange.R.noalias() = base.R * tool.R;
    flange.p.noalias() = flange.R * gripperToFlange_.p;
  } else {
    const Mat3 gripperR = base.R * tool.R;
    flange.R.noalias() = gripperR * gripperToFlange_.R;
    flange.p.noalias() = gripperR * gripperToFlange_.p;
  }
  flange.p += out.gripperPoint;
  // A pose out of reach is moved to the nearest reachable one (wrist centre pulled in);
  // its cost is that pose's H plus k_R e², whose gradient points back into the reach.
  out.excess = projectIntoReach(model_, flange, p_.reachMargin, out.inward);
}

IkStatus Corrector::solveSample(const Pose& flange, double excess, const JointVector& seed, const JointTrig& seedTrig,
                                JointVector& q, JointTrig& trig, bool& outside) const noexcept {
  // The solution continued from the previous sample: its branch, unless near a singular
  // set (the arm follows a path on one branch; see solveIkOnBranch).
  IkStatus status = solveIkOnBranch(model_, flange, seed, seedTrig, q, trig);
  outside = excess > 0.0;
  if (status == IkStatus::kNoSolutionWithinLimits) {
    // That branch leaves the joint limits here: the same branch ignoring the limits (one
    // straight-line solve), and the joint-limit penalty, which keeps growing past the
    // limit, pushes the path back.
    status = solveIkOnBranch(relaxed_, flange, seed, seedTrig, q, trig);
    outside = true;
  }
  return status;
}

double Corrector::costAt(const SampleReach& reach, const JointVector& q,
                         const JointTrig& trig, const LinkFrames& cameraFrames, const PlacedObstacles* obstacles,
                         CollisionWarmStart* warm, Vec6& gradient, CostBreakdown* terms) const noexcept {
  LinkFrames frames;
  linkFrames(relaxed_, trig, frames);
  const WristCentreJacobian J = wristCentreJacobian(frames);  // for H_S and the solve below
  const CostBreakdown h = obstacles != nullptr ? cost_.evaluate(frames, J, q, *obstacles, warm)
                                               : cost_.evaluate(frames, J, q, cameraFrames, warm);
  if (terms) *terms = h;

  // The damped J^-T ∇H, solved at the wrist centre where J is block-triangular (two
  // 3×3 solves, wrist_jacobian.hpp): exact where the arm is far from singular (μ = 0
  // outside the band), bounded near it.
  const double w = std::abs(J.detA * J.detB);
  Vec6 x;
  if (w < p_.dampingBand) {
    const double fade = 1.0 - (w / p_.dampingBand) * (w / p_.dampingBand);
    // A floor keeps the blocks' normal matrices positive definite at an exact singularity.
    const double mu2 = std::max(p_.damping * p_.damping * fade, 1e-12);
    x = dampedTransposeSolve(J, h.gradient, mu2);
  } else {
    x = transposeSolve(J, h.gradient);  // μ = 0 here: the damped solve's limit, by Cramer
  }
  // The wrench (force f, torque m) at the wrist centre, moved to the gripper point: the
  // force is the same, the torque gains (p_w − p_g) × f.
  gradient.head<3>() = x.head<3>();
  gradient.tail<3>() = x.tail<3>() + (J.centre - reach.gripperPoint).cross(x.head<3>());
  double H = h.H;
  if (reach.excess > 0.0) {
    H += p_.reachWeight * reach.excess * reach.excess;
    gradient.head<3>() -= 2.0 * p_.reachWeight * reach.excess * reach.inward;
  }
  if (!gradient.allFinite() || !std::isfinite(H)) {
    gradient.setZero();
    return p_.reachWeight;
  }
  return H;
}

double Corrector::sampleCost(const Pose& baseToGripper, JointVector& seed, const LinkFrames& cameraFrames,
                             Vec6& gradient, CostBreakdown* terms, bool* unreachable,
                             CollisionWarmStart* warm, const PlacedObstacles* obstacles,
                             JointTrig* seedTrig) const noexcept {
  Pose flange;
  SampleReach reach;
  placeSample(baseToGripper, Pose{}, flange, reach);
  JointVector q;
  JointTrig trig;
  bool outside = false;
  const IkStatus status =
      solveSample(flange, reach.excess, seed, seedTrig != nullptr ? *seedTrig : jointTrig(model_, seed), q, trig, outside);
  if (unreachable) *unreachable = outside;
  if (status != IkStatus::kOk) {
    // Only non-finite or degenerate input gets here: a defined cost, no push.
    gradient.setZero();
    if (terms) *terms = CostBreakdown{};
    return p_.reachWeight;
  }
  seed = q;
  if (seedTrig != nullptr) *seedTrig = trig;
  return costAt(reach, q, trig, cameraFrames, obstacles, warm, gradient, terms);
}

void Corrector::beginPass(const Trajectory& trajectory, double uNow, const Pose& baseToObject,
                          const JointVector& q) noexcept {
  snapshot_ = trajectory;
  baseToObject_ = baseToObject;
  anchoredSamples(uNow, p_.samples, grid_);
  if (gridBasisCount_ != trajectory.controlPointCount()) {
    SampleGrid all;
    anchoredSamples(0.0, p_.samples, all);  // u_now = 0: every grid point, k = s
    for (int k = 0; k < all.count; ++k) {
      gridBasis_[static_cast<std::size_t>(k)] =
          basisValues(trajectory.position().knots(), all.u[static_cast<std::size_t>(k)]);
    }
    gridBasisCount_ = trajectory.controlPointCount();
  }
  building_ = CorrectionResult{};
  building_.uStart = grid_.u[0];
  building_.firstMovable = trajectory.span(uNow) + 1;
  seed_ = q;
  seedTrig_ = jointTrig(model_, q);
  next_ = 0;
  inPass_ = true;
}

void Corrector::runSamples(int count, const LinkFrames& cameraFrames) noexcept {
  const int end = next_ + count < grid_.count ? next_ + count : grid_.count;
  // The camera arm is held fixed for the step: its shapes are placed once, not per sample.
  cost_.collisionCost().placeObstacles(cameraFrames, obstacles_);
  // kIkChainLength samples at a time: their poses first, then their IK as one chain along
  // the path (SIMD lanes, solveIkOnBranchChain), then their costs, in path order.
  constexpr int kBlock = kIkChainLength;
  for (int s = next_; s < end; s += kBlock) {
    const int n = end - s < kBlock ? end - s : kBlock;
    // Members, not locals: their types' initialisers would clear ~2 KiB per block.
    std::array<TrajectorySample, kBlock>& sample = block_.sample;
    std::array<SampleReach, kBlock>& reach = block_.reach;
    std::array<Pose, kBlock>& flange = block_.flange;
    for (int k = 0; k < n; ++k) {
      const auto K = static_cast<std::size_t>(k);
      const auto S = static_cast<std::size_t>(s + k);
      const int gridPoint = grid_.gridIndex[S];
      if (gridPoint >= 0) {
        snapshot_.sample(grid_.u[S], gridBasis_[static_cast<std::size_t>(gridPoint)], sample[K]);
      } else {
        snapshot_.sample(grid_.u[S], sample[K]);
      }
      placeSample(baseToObject_, sample[K].pose, flange[K], reach[K]);
    }
    solveBlock(n);
    for (int k = 0; k < n; ++k) {
      const auto K = static_cast<std::size_t>(k);
      accumulate(s + k, sample[K], reach[K], block_.solved[K], block_.outside[K], block_.q[K], block_.trig[K],
                 cameraFrames);
    }
  }
  next_ = end;
}

void Corrector::solveBlock(int n) noexcept {
  // As one chain along the path while it holds (solveIkOnBranchChain); the pose it stops
  // at one by one with sampleCost's fallbacks, then the chain again from there.
  for (int k = 0; k < n;) {
    const auto K = static_cast<std::size_t>(k);
    const auto rest = static_cast<std::size_t>(n - k);
    const int chained =
        solveIkOnBranchChain(model_, std::span<const Pose>(&block_.flange[K], rest), seed_, seedTrig_,
                             std::span<JointVector>(&block_.q[K], rest), std::span<JointTrig>(&block_.trig[K], rest));
    for (int c = k; c < k + chained; ++c) {
      const auto C = static_cast<std::size_t>(c);
      block_.solved[C] = true;
      block_.outside[C] = block_.reach[C].excess > 0.0;
    }
    k += chained;
    if (chained > 0) {
      seed_ = block_.q[static_cast<std::size_t>(k - 1)];
      seedTrig_ = block_.trig[static_cast<std::size_t>(k - 1)];
    }
    if (k == n) break;
    const auto J = static_cast<std::size_t>(k);
    block_.solved[J] = solveSample(block_.flange[J], block_.reach[J].excess, seed_, seedTrig_, block_.q[J],
                                   block_.trig[J], block_.outside[J]) == IkStatus::kOk;
    if (block_.solved[J]) {
      seed_ = block_.q[J];
      seedTrig_ = block_.trig[J];
    }
    ++k;  // every round moves on by at least one pose
  }
}

void Corrector::accumulate(int s, const TrajectorySample& sample, const SampleReach& reach,
                           bool solved, bool outside, const JointVector& q, const JointTrig& trig,
                           const LinkFrames& cameraFrames) noexcept {
  Vec6 g;
  CostBreakdown terms;
  double H = p_.reachWeight;  // an IK failure (non-finite or degenerate input only): defined cost, no push
  if (solved) {
    H = costAt(reach, q, trig, cameraFrames, &obstacles_, &warm_, g, &terms);
  } else {
    g.setZero();
  }
  const double w = grid_.weight[static_cast<std::size_t>(s)];
  building_.integratedCost += w * H;
  building_.maxCost = H > building_.maxCost ? H : building_.maxCost;
  building_.unreachableSamples += outside ? 1 : 0;
  if (s == 0) building_.atStart = terms;
  if (H == 0.0) return;
  // Into the object frame, where the control points live.
  const Mat3 Rt = baseToObject_.R.transpose();
  const Vec3 gp = Rt * g.head<3>();
  std::array<Vec3, kActivePoints> gth;
  sample.orientationSensitivity.transposeTimes(Rt * g.tail<3>(), gth);
  for (int k = 0; k < kActivePoints; ++k) {
    const int i = sample.firstIndex + k;
    if (i < building_.firstMovable) continue;
    ControlPointTwist& t = building_.twist[static_cast<std::size_t>(i)];
    t.linear -= p_.gain * w * sample.positionWeight[static_cast<std::size_t>(k)] * gp;
    t.angular -= p_.gain * w * gth[static_cast<std::size_t>(k)];
  }
}

void Corrector::finishPass() noexcept {
  // The last control point is the pre-grasp pose: at distance r from the object, pointing
  // at it. Its correction is projected onto its motion directions (the operator's own
  // m1, m2, m3, which keep both), so the corrector moves the goal around the object but
  // never off that sphere or off its aim.
  const int last = snapshot_.controlPointCount() - 1;
  if (last >= building_.firstMovable) {
    const MotionDirectionMatrix Q = motionDirections(snapshot_.position().controlPoint(last));
    ControlPointTwist& t = building_.twist[static_cast<std::size_t>(last)];
    Vec6 pi;
    pi << t.linear, t.angular;
    const Mat3 QtQ = Q.transpose() * Q + 1e-9 * Mat3::Identity();
    const Vec6 projected = Q * QtQ.ldlt().solve(Q.transpose() * pi);
    t.linear = projected.head<3>();
    t.angular = projected.tail<3>();
  }
  double sum = 0.0;
  int movable = 0;
  for (int i = building_.firstMovable; i < snapshot_.controlPointCount(); ++i) {
    const ControlPointTwist& t = building_.twist[static_cast<std::size_t>(i)];
    sum += t.linear.squaredNorm() + t.angular.squaredNorm();
    ++movable;
  }
  building_.magnitude = movable > 0 ? std::sqrt(sum / movable) : 0.0;
  building_.pass = result_.pass + 1;
  result_ = building_;
  inPass_ = false;
}

bool Corrector::step(const Trajectory& trajectory, double uNow, const Pose& baseToObject,
                     const JointVector& qMeasured, const LinkFrames& cameraFrames) noexcept {
  if (!inPass_) beginPass(trajectory, uNow, baseToObject, qMeasured);
  runSamples(p_.samplesPerTick, cameraFrames);
  if (next_ < grid_.count) return false;
  finishPass();
  return true;
}

const CorrectionResult& Corrector::fullPass(const Trajectory& trajectory, double uNow, const Pose& baseToObject,
                                            const JointVector& qMeasured, const LinkFrames& cameraFrames) noexcept {
  beginPass(trajectory, uNow, baseToObject, qMeasured);
  runSamples(grid_.count, cameraFrames);
  finishPass();
  return result_;
}

}  // namespace isc
