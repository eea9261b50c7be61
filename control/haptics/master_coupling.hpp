#pragma once
// The master side of Sect. III-D: operator commands from the handle position (eq. 14)
// and the force on the handle (eq. 15, 17), saturated to the device limits.
#include <string>

#include "control/haptics/master_types.hpp"
#include "control/math/types.hpp"
#include "control/parameters/parameter.hpp"

namespace isc {

struct MasterCouplingParameters {
  /// K_λ of eq. (14), diagonal, on the three command DOFs (λ per m of handle travel).
  Vec3 K_lambda = Vec3::Constant(1.0);
  /// k_u: λ_u per rad of the fourth DOF (the motion along the trajectory).
  double k_u = 1.0;
  /// B_M of eq. (15), diagonal (N·s/m ×3, N·m·s/rad), > 0.
  MasterVector B_M = (MasterVector() << 5.0, 5.0, 5.0, 0.05).finished();
  /// K_M of eq. (15), diagonal soft centring spring (N/m ×3, N·m/rad), > 0.
  MasterVector K_M = (MasterVector() << 150.0, 150.0, 150.0, 1.5).finished();
  /// Device limits (Virtuose 6D): 30 N on translations, 3 N·m on the rotation.
  MasterVector tau_max = (MasterVector() << 30.0, 30.0, 30.0, 3.0).finished();

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<MasterCouplingParameters> parameters();
  std::string validate() const;
};

/// Operator commands of eq. (14): λ = K_λ y_M,1..3 and λ_u = k_u y_M,4.
struct MasterCommand {
  Vec3 lambda = Vec3::Zero();
  double lambda_u = 0.0;
};

class MasterCoupling {
 public:
  /// Throws std::invalid_argument with validate()'s message.
  explicit MasterCoupling(const MasterCouplingParameters& parameters);

  /// Eq. (14). Non-finite y_M gives zero commands.
  MasterCommand command(const MasterVector& y_M) const noexcept;

  /// ψ = K_M⁻¹ f (m) on the three command DOFs, from the cue f (N) of eq. (16); the fourth
  /// DOF gets no cue (ψ_4 = 0), so its spring only centres it. Non-finite f gives ψ = 0.
  MasterVector setPosition(const Vec3& f) const noexcept;

  /// Eq. (17): τ = −B_M ẏ_M − K_M (y_M − ψ̄), each entry clamped to ±tau_max. With ψ̄ from
  /// PspmModulator, ẏ_M should be the backward difference (y_k − y_{k−1})/T the modulator's
  /// harvested dissipation assumes. Any non-finite input gives τ = 0, never NaN.
  /// Saturation guards the device; it is not part of PSPM's passivity argument (clamping can
  /// remove damping the reservoir was credited for), so gains are chosen to stay inside it.
  MasterVector force(const MasterVector& y_M, const MasterVector& y_M_dot, const MasterVector& psi_bar) const noexcept;

  const MasterCouplingParameters& parameters() const noexcept { return p_; }

 private:
  MasterCouplingParameters p_;
};

}  // namespace isc
