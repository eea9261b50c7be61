#pragma once
// Closed-form inverse kinematics of the Viper (spherical wrist): up to 8 solutions,
// 2 shoulder (q1) x 2 elbow (q3) x 2 wrist flips (q4, q5, q6). Fixed work, no
// iteration, no allocation; an unreachable pose is a status, never a NaN.
#include <array>
#include <cstdint>
#include <span>

#include "control/math/types.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "control/robot/viper_model.hpp"

namespace isc {

enum class IkStatus : std::uint8_t {
  kOk = 0,
  kUnreachable,             ///< the wrist centre is out of the arm's reach (or the pose is not finite)
  kNoSolutionWithinLimits,  ///< reachable, but every solution violates a joint limit
};

const char* toString(IkStatus status) noexcept;

struct IkSolutions {
  std::array<JointVector, 8> q{};
  int count = 0;
};

/// Thresholds below which a configuration is treated as exactly singular.
struct IkTolerances {
  double wrist = 1e-10;     ///< |sin q5|: only q4 + q6 is determined; q4 is kept from the reference
  double shoulder = 1e-10;  ///< m, wrist centre distance from the joint-1 axis: q1 kept from the reference
  double elbow = 1e-12;     ///< slack on |cos| of the elbow angle before a pose counts as out of reach
};

/// All solutions for 0_T_flange within the joint limits. Each joint is shifted by
/// ±2pi to the in-range value nearest `reference`. The reference also fixes q1 at the
/// shoulder singularity and q4 at the wrist singularity.
IkStatus solveIkAll(const ViperModel& model, const Pose& flange, const JointVector& reference,
                    IkSolutions& out, const IkTolerances& tol = {}) noexcept;

/// The solution within limits nearest (Euclidean, rad) to `reference`; `out` is left
/// untouched unless the status is kOk.
IkStatus solveIkNearest(const ViperModel& model, const Pose& flange, const JointVector& reference,
                        JointVector& out, const IkTolerances& tol = {}) noexcept;

/// The solution on the same branch (shoulder, elbow, wrist flip) as `seed`, the natural
/// continuation along a path sampled finely enough; a third of solveIkNearest's work.
/// Falls back to solveIkNearest when the seed is within ~0.1 (sine of the branch
/// angle) of a singular set, where branches meet, or when that branch has no solution
/// within limits.
IkStatus solveIkContinued(const ViperModel& model, const Pose& flange, const JointVector& seed, JointVector& out,
                          const IkTolerances& tol = {}) noexcept;

/// The same without the fallback when the seed's branch leaves the limits: returns
/// kNoSolutionWithinLimits then, even if another branch is within them. What a path
/// needs: the arm cannot change branch without passing a singular set, so a pose whose
/// in-limit solutions all lie on other branches is, for the arm on this branch, beyond
/// its limits. Near a singular set (where branches meet) and when this shoulder cannot
/// reach, it still searches every branch.
IkStatus solveIkOnBranch(const ViperModel& model, const Pose& flange, const JointVector& seed, JointVector& out,
                         const IkTolerances& tol = {}) noexcept;
/// The same, and on kOk the sines and cosines of the solution's DH angles (what
/// linkFrames needs next): on the seed's branch they come out of the closed form itself.
IkStatus solveIkOnBranch(const ViperModel& model, const Pose& flange, const JointVector& seed, JointVector& out,
                         JointTrig& trig, const IkTolerances& tol = {}) noexcept;
/// The same with the seed's sines and cosines given (jointTrig(model, seed), or `trig` of
/// the previous solve along a path), which tell its branch without evaluating them again.
IkStatus solveIkOnBranch(const ViperModel& model, const Pose& flange, const JointVector& seed,
                         const JointTrig& seedTrig, JointVector& out, JointTrig& trig,
                         const IkTolerances& tol = {}) noexcept;

/// Poses solved at once by solveIkOnBranchChain (SIMD lanes).
inline constexpr int kIkChainLength = 4;

/// Consecutive poses of a path, each solved as solveIkOnBranch would with the solution
/// before it as its seed (the first with `seed`, `seedTrig`), up to kIkChainLength of them
/// at once in SIMD lanes. The chain stops at the first pose that solveIkOnBranch would not
/// solve on the chain's branch — one near a singular set, out of the branch's reach or its
/// limits, or whose predecessor tells another branch — and returns how many it solved
/// (out[k], trig[k] for k below that). The caller solves the pose it stopped at one by one
/// (with whatever fallback it uses) and chains on from there.
int solveIkOnBranchChain(const ViperModel& model, std::span<const Pose> flanges, const JointVector& seed,
                         const JointTrig& seedTrig, std::span<JointVector> out, std::span<JointTrig> trig,
                         const IkTolerances& tol = {}) noexcept;

}  // namespace isc
