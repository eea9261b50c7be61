#pragma once
// H_S of Sect. IV, the singularity term of eq. (18), as a barrier on the
// manipulability w = |det J| of the flange Jacobian (control/robot/manipulability.hpp).
#include <string>

#include "control/costs/cost_value.hpp"
#include "control/parameters/parameter.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "control/robot/wrist_jacobian.hpp"

namespace isc {

enum class SingularityBarrier {
  /// H_S = k_S (1/w − 1/ε)² for w < ε, 0 otherwise: zero with zero slope at w = ε (C¹)
  /// and growing without bound as w → 0, whatever the sign of det J.
  kInverseManipulability,
  /// H_S = k_S / det(J) for det(J) <= ε, 0 otherwise, as printed in the paper, kept only to
  /// reproduce its figures. Its three defects (notes, "Costs"): det J changes sign, so for
  /// det < 0 the "cost" is negative, a reward that pulls the arm *into* the singularity; H
  /// jumps from k_S/ε to 0 at det = ε; and its gradient −k_S/det² · ∂det/∂q grows like 1/det².
  kPaperInverseDeterminant,
};

struct SingularityCostParameters {
  double k_S = 1e-6;      ///< scaling factor k_S (m^6 for the default barrier, m^3 for the paper's)
  double epsilon = 0.01;  ///< activation threshold ε on w = |det J| (m^3), > 0
  /// Floor w_min (m^3), 0 < w_min < ε, below which the barrier is continued so that H stays
  /// finite at w = 0: for the default barrier by its first-order Taylor continuation at w_min
  /// (value and slope continuous, so H stays C¹); for the paper's by clamping |det| at w_min
  /// (H constant, gradient 0 there, as discontinuous as the original at ε).
  double w_min = 1e-4;
  SingularityBarrier barrier = SingularityBarrier::kInverseManipulability;

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<SingularityCostParameters> parameters();
  /// Empty when usable; otherwise the name of the bad parameter and why.
  std::string validate() const;
};

class SingularityCost {
 public:
  /// Throws std::invalid_argument with validate()'s message.
  explicit SingularityCost(const SingularityCostParameters& parameters);

  /// H_S and dH_S/dq from the link frames of q (no second FK).
  CostValue evaluate(const LinkFrames& frames) const noexcept;
  /// The same from the frames' wrist-centre Jacobian (shared with the corrector's solve).
  CostValue evaluate(const WristCentreJacobian& J) const noexcept;

  const SingularityCostParameters& parameters() const noexcept { return p_; }

 private:
  SingularityCostParameters p_;
};

}  // namespace isc
