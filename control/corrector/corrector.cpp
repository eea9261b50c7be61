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

ParameterList<CorrectorParameters> CorrectorParameters::parameters() {
  using P = CorrectorParameters;
  static constexpr Parameter<P> kList[] = {
      {"samples", &P::samples, "", Interval::closed(2, kMaxSamples), 1.0, "S: samples of the trajectory's remaining part per pass"},
      {"samples_per_tick", &P::samplesPerTick, "", Interval::closed(1, kMaxSamples), 1.0,
       "samples evaluated per tick, at most S (default S: one pass per tick; docs/corrector.md, staleness)"},
      {"gain", &P::gain, "", Interval::closed(0.0, 1e6), 1.0, "k_A: the descent rate of the correction"},
      {"damping", &P::damping, "", Interval::closed(0.0, 0.999), 1.0, "μ of the damped least squares"},
      {"damping_band_m3", &P::dampingBand, "m³", Interval::closed(1e-9, 0.999), 1.0,
       "manipulability below which the damping fades in"},
      {"reach_weight", &P::reachWeight, "1/m²", Interval::closed(1e-9, 1e9), 1.0,
       "k_R: cost per m² of wrist-centre excess beyond the reach"},
      {"reach_margin_m", &P::reachMargin, "m", Interval::closed(1e-9, 0.099), 1.0, "a projected pose stays this far inside the reach"},
  };
  return kList;
}

std::string CorrectorParameters::validate() const {
  if (std::string why = checkRanges(*this, parameters()); !why.empty()) return why;
  if (samplesPerTick > samples) return "samples_per_tick: must be at most samples";
  if (!flangeToGripper.R.allFinite() || !flangeToGripper.p.allFinite() ||
      !(flangeToGripper.R.transpose() * flangeToGripper.R).isApprox(Mat3::Identity(), 1e-9)) {
    return "flange_to_gripper: must be a finite rigid transform";
  }
  return "";
}

CorrectorModel::CorrectorModel(const ViperModel& gripperArm, const ConstraintCost& cost,
                               const CorrectorParameters& parameters)
    : model_(gripperArm),
      relaxed_(relaxedLimits(gripperArm)),
      cost_(cost),
      p_(checked(parameters)),
      gripperToFlange_(parameters.flangeToGripper.inverse()),
      tcpIsOffset_(gripperToFlange_.R == Mat3::Identity()) {}

void CorrectorModel::placeSample(const Pose& base, const Pose& tool, Pose& flange, SampleReach& out) const noexcept {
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

IkStatus CorrectorModel::solveSample(const Pose& flange, double excess, const JointVector& seed, const JointTrig& seedTrig,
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

double CorrectorModel::costAt(const SampleReach& reach, const JointVector& q,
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

double CorrectorModel::sampleCost(const Pose& baseToGripper, JointVector& seed, const LinkFrames& cameraFrames,
                                  Vec6& gradient, SampleWorkspace& ws) const noexcept {
  Pose flange;
  SampleReach reach;
  placeSample(baseToGripper, Pose{}, flange, reach);
  JointVector q;
  JointTrig trig;
  bool outside = false;
  const IkStatus status =
      solveSample(flange, reach.excess, seed, ws.seedTrigKnown ? ws.seedTrig : jointTrig(model_, seed), q, trig, outside);
  ws.unreachable = outside;
  if (status != IkStatus::kOk) {
    // Only non-finite or degenerate input gets here: a defined cost, no push.
    gradient.setZero();
    ws.terms = CostBreakdown{};
    return p_.reachWeight;
  }
  seed = q;
  if (ws.seedTrigKnown) ws.seedTrig = trig;
  return costAt(reach, q, trig, cameraFrames, nullptr, ws.warmStart ? &ws.warm : nullptr, gradient, &ws.terms);
}

double CorrectorModel::sampleCost(const Pose& baseToGripper, JointVector& seed, const LinkFrames& cameraFrames,
                                  Vec6& gradient) const noexcept {
  SampleWorkspace cold;
  return sampleCost(baseToGripper, seed, cameraFrames, gradient, cold);
}

Corrector::Corrector(const ViperModel& gripperArm, const ConstraintCost& cost, const CorrectorParameters& parameters)
    : model_(gripperArm, cost, parameters) {}

void Corrector::beginPass(const Trajectory& trajectory, double uNow, const Pose& baseToObject,
                          const JointVector& q) noexcept {
  ws_.snapshot = trajectory;
  ws_.baseToObject = baseToObject;
  anchoredSamples(uNow, model_.parameters().samples, ws_.grid);
  if (ws_.gridBasisCount != trajectory.controlPointCount()) {
    SampleGrid all;
    anchoredSamples(0.0, model_.parameters().samples, all);  // u_now = 0: every grid point, k = s
    for (int k = 0; k < all.count; ++k) {
      ws_.gridBasis[static_cast<std::size_t>(k)] =
          basisValues(trajectory.position().knots(), all.u[static_cast<std::size_t>(k)]);
    }
    ws_.gridBasisCount = trajectory.controlPointCount();
  }
  ws_.building = CorrectionResult{};
  ws_.building.uStart = ws_.grid.u[0];
  ws_.building.firstMovable = trajectory.span(uNow) + 1;
  ws_.seed = q;
  ws_.seedTrig = jointTrig(model_.arm(), q);
  ws_.next = 0;
  ws_.inPass = true;
}

void Corrector::runSamples(int count, const LinkFrames& cameraFrames) noexcept {
  const int end = ws_.next + count < ws_.grid.count ? ws_.next + count : ws_.grid.count;
  // The camera arm is held fixed for the step: its shapes are placed once, not per sample.
  model_.cost().collisionCost().placeObstacles(cameraFrames, ws_.obstacles);
  // kIkChainLength samples at a time: their poses first, then their IK as one chain along
  // the path (SIMD lanes, solveIkOnBranchChain), then their costs, in path order.
  constexpr int kBlock = kIkChainLength;
  for (int s = ws_.next; s < end; s += kBlock) {
    const int n = end - s < kBlock ? end - s : kBlock;
    // Workspace fields, not locals: their types' initialisers would clear ~2 KiB per block.
    std::array<TrajectorySample, kBlock>& sample = ws_.block.sample;
    std::array<SampleReach, kBlock>& reach = ws_.block.reach;
    std::array<Pose, kBlock>& flange = ws_.block.flange;
    for (int k = 0; k < n; ++k) {
      const auto K = static_cast<std::size_t>(k);
      const auto S = static_cast<std::size_t>(s + k);
      const int gridPoint = ws_.grid.gridIndex[S];
      if (gridPoint >= 0) {
        ws_.snapshot.sample(ws_.grid.u[S], ws_.gridBasis[static_cast<std::size_t>(gridPoint)], sample[K]);
      } else {
        ws_.snapshot.sample(ws_.grid.u[S], sample[K]);
      }
      model_.placeSample(ws_.baseToObject, sample[K].pose, flange[K], reach[K]);
    }
    solveBlock(n);
    for (int k = 0; k < n; ++k) {
      const auto K = static_cast<std::size_t>(k);
      accumulate(s + k, sample[K], reach[K], ws_.block.solved[K], ws_.block.outside[K], ws_.block.q[K], ws_.block.trig[K],
                 cameraFrames);
    }
  }
  ws_.next = end;
}

void Corrector::solveBlock(int n) noexcept {
  // As one chain along the path while it holds (solveIkOnBranchChain); the pose it stops
  // at one by one with sampleCost's fallbacks, then the chain again from there.
  for (int k = 0; k < n;) {
    const auto K = static_cast<std::size_t>(k);
    const auto rest = static_cast<std::size_t>(n - k);
    const int chained =
        solveIkOnBranchChain(model_.arm(), std::span<const Pose>(&ws_.block.flange[K], rest), ws_.seed, ws_.seedTrig,
                             std::span<JointVector>(&ws_.block.q[K], rest), std::span<JointTrig>(&ws_.block.trig[K], rest));
    for (int c = k; c < k + chained; ++c) {
      const auto C = static_cast<std::size_t>(c);
      ws_.block.solved[C] = true;
      ws_.block.outside[C] = ws_.block.reach[C].excess > 0.0;
    }
    k += chained;
    if (chained > 0) {
      ws_.seed = ws_.block.q[static_cast<std::size_t>(k - 1)];
      ws_.seedTrig = ws_.block.trig[static_cast<std::size_t>(k - 1)];
    }
    if (k == n) break;
    const auto J = static_cast<std::size_t>(k);
    ws_.block.solved[J] = model_.solveSample(ws_.block.flange[J], ws_.block.reach[J].excess, ws_.seed, ws_.seedTrig, ws_.block.q[J],
                                   ws_.block.trig[J], ws_.block.outside[J]) == IkStatus::kOk;
    if (ws_.block.solved[J]) {
      ws_.seed = ws_.block.q[J];
      ws_.seedTrig = ws_.block.trig[J];
    }
    ++k;  // every round moves on by at least one pose
  }
}

void Corrector::accumulate(int s, const TrajectorySample& sample, const SampleReach& reach,
                           bool solved, bool outside, const JointVector& q, const JointTrig& trig,
                           const LinkFrames& cameraFrames) noexcept {
  Vec6 g;
  CostBreakdown terms;
  double H = model_.parameters().reachWeight;  // an IK failure (non-finite or degenerate input only): defined cost, no push
  if (solved) {
    H = model_.costAt(reach, q, trig, cameraFrames, &ws_.obstacles, &ws_.warm, g, &terms);
  } else {
    g.setZero();
  }
  const double w = ws_.grid.weight[static_cast<std::size_t>(s)];
  ws_.building.integratedCost += w * H;
  ws_.building.maxCost = H > ws_.building.maxCost ? H : ws_.building.maxCost;
  ws_.building.unreachableSamples += outside ? 1 : 0;
  if (s == 0) ws_.building.atStart = terms;
  if (H == 0.0) return;
  // Into the object frame, where the control points live.
  const Mat3 Rt = ws_.baseToObject.R.transpose();
  const Vec3 gp = Rt * g.head<3>();
  std::array<Vec3, kActivePoints> gth;
  sample.orientationSensitivity.transposeTimes(Rt * g.tail<3>(), gth);
  for (int k = 0; k < kActivePoints; ++k) {
    const int i = sample.firstIndex + k;
    if (i < ws_.building.firstMovable) continue;
    ControlPointTwist& t = ws_.building.twist[static_cast<std::size_t>(i)];
    t.linear -= model_.parameters().gain * w * sample.positionWeight[static_cast<std::size_t>(k)] * gp;
    t.angular -= model_.parameters().gain * w * gth[static_cast<std::size_t>(k)];
  }
}

void Corrector::finishPass() noexcept {
  // The last control point is the pre-grasp pose: at distance r from the object, pointing
  // at it. Its correction is projected onto its motion directions (the operator's own
  // m1, m2, m3, which keep both), so the corrector moves the goal around the object but
  // never off that sphere or off its aim.
  const int last = ws_.snapshot.controlPointCount() - 1;
  if (last >= ws_.building.firstMovable) {
    const MotionDirectionMatrix Q = motionDirections(ws_.snapshot.position().controlPoint(last));
    ControlPointTwist& t = ws_.building.twist[static_cast<std::size_t>(last)];
    Vec6 pi;
    pi << t.linear, t.angular;
    const Mat3 QtQ = Q.transpose() * Q + 1e-9 * Mat3::Identity();
    const Vec6 projected = Q * QtQ.ldlt().solve(Q.transpose() * pi);
    t.linear = projected.head<3>();
    t.angular = projected.tail<3>();
  }
  double sum = 0.0;
  int movable = 0;
  for (int i = ws_.building.firstMovable; i < ws_.snapshot.controlPointCount(); ++i) {
    const ControlPointTwist& t = ws_.building.twist[static_cast<std::size_t>(i)];
    sum += t.linear.squaredNorm() + t.angular.squaredNorm();
    ++movable;
  }
  ws_.building.magnitude = movable > 0 ? std::sqrt(sum / movable) : 0.0;
  ws_.building.pass = ws_.result.pass + 1;
  ws_.result = ws_.building;
  ws_.inPass = false;
}

bool Corrector::step(const Trajectory& trajectory, double uNow, const Pose& baseToObject,
                     const JointVector& qMeasured, const LinkFrames& cameraFrames) noexcept {
  if (!ws_.inPass) beginPass(trajectory, uNow, baseToObject, qMeasured);
  runSamples(model_.parameters().samplesPerTick, cameraFrames);
  if (ws_.next < ws_.grid.count) return false;
  finishPass();
  return true;
}

const CorrectionResult& Corrector::fullPass(const Trajectory& trajectory, double uNow, const Pose& baseToObject,
                                            const JointVector& qMeasured, const LinkFrames& cameraFrames) noexcept {
  beginPass(trajectory, uNow, baseToObject, qMeasured);
  runSamples(ws_.grid.count, cameraFrames);
  finishPass();
  return ws_.result;
}

}  // namespace isc
