#pragma once
// The kinematic model of an Adept Viper S850 (ViSP's vpViper850 parameters):
// standard Denavit–Hartenberg rows, the flange offset and the joint limits.
// Numbers come from config/robot/*.toml; nothing here hard-codes a length.
#include <array>
#include <stdexcept>
#include <string>

#include "control/math/types.hpp"
#include "control/robot/joint_limits.hpp"

namespace isc {

/// One standard DH row: T = Rz(theta) Tz(d) Tx(a) Rx(alpha), theta = q + theta_offset.
struct DhRow {
  double a = 0.0;             ///< m
  double d = 0.0;             ///< m
  double alpha = 0.0;         ///< rad
  double theta_offset = 0.0;  ///< rad
};

/// A parameter set the model cannot use: which parameter ("a", "d", "alpha",
/// "theta_offset", "flange_d", "lower", "upper", "margin"), of which joint (0-based,
/// -1 when not per joint), and why.
class ViperParameterError : public std::invalid_argument {
 public:
  ViperParameterError(std::string parameter, int joint, const std::string& problem)
      : std::invalid_argument(problem), parameter_(std::move(parameter)), joint_(joint) {}
  const std::string& parameter() const noexcept { return parameter_; }
  int joint() const noexcept { return joint_; }

 private:
  std::string parameter_;
  int joint_;
};

struct ViperParameters {
  std::array<DhRow, 6> dh{};
  double flange_d = 0.0;  ///< m, wrist centre to flange along z6 (wrist + tool changer)
  JointLimits limits{};
};

/// Constant model built once at start-up: the parameters plus the values the
/// 1 kHz code would otherwise recompute (cos/sin of alpha, the elbow triangle).
class ViperModel {
 public:
  /// Checks that the parameters describe the arm the closed-form IK is written
  /// for (shoulder offset, planar elbow, spherical wrist); throws
  /// std::invalid_argument naming the offending parameter otherwise.
  explicit ViperModel(const ViperParameters& parameters);

  const ViperParameters& parameters() const noexcept { return p_; }
  const DhRow& dh(int joint) const noexcept { return p_.dh[static_cast<std::size_t>(joint)]; }
  const JointLimits& limits() const noexcept { return p_.limits; }
  double flangeOffset() const noexcept { return p_.flange_d; }
  double cosAlpha(int joint) const noexcept { return cos_alpha_[static_cast<std::size_t>(joint)]; }
  double sinAlpha(int joint) const noexcept { return sin_alpha_[static_cast<std::size_t>(joint)]; }

  /// Elbow triangle: forearm vector (a3, d4) as length and angle (m, rad).
  double forearmLength() const noexcept { return forearm_length_; }
  double cosForearmAngle() const noexcept { return cos_beta_; }
  double sinForearmAngle() const noexcept { return sin_beta_; }
  double forearmAngle() const noexcept { return beta_; }

 private:
  ViperParameters p_;
  std::array<double, 6> cos_alpha_{};
  std::array<double, 6> sin_alpha_{};
  double forearm_length_ = 0.0;
  double beta_ = 0.0;
  double cos_beta_ = 1.0;
  double sin_beta_ = 0.0;
};

}  // namespace isc
