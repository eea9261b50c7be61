#include "control/robot/viper_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace isc {
namespace {

constexpr double kPi = std::numbers::pi;
// Angles in the DH table are structural (0, ±90°): allow only rounding of the config value.
constexpr double kAngleTolerance = 1e-12;

void require(bool ok, const char* parameter, int joint, const std::string& what) {
  if (!ok) {
    throw ViperParameterError(parameter, joint, joint >= 0 ? "joint " + std::to_string(joint + 1) + ": " + what : what);
  }
}

}  // namespace

ViperModel::ViperModel(const ViperParameters& parameters) : p_(parameters) {
  // The closed-form IK assumes: joint 1 vertical with a shoulder offset a1, joints 2
  // and 3 parallel (a planar elbow), joints 4–6 intersecting in one point.
  constexpr std::array<double, 6> kAlpha{-kPi / 2, 0.0, -kPi / 2, kPi / 2, -kPi / 2, 0.0};
  for (int i = 0; i < 6; ++i) {
    const DhRow& row = p_.dh[static_cast<std::size_t>(i)];
    require(std::isfinite(row.a), "a", i, "must be finite");
    require(std::isfinite(row.d), "d", i, "must be finite");
    require(std::isfinite(row.theta_offset), "theta_offset", i, "must be finite");
    require(std::fabs(row.alpha - kAlpha[static_cast<std::size_t>(i)]) < kAngleTolerance, "alpha", i,
            "alpha must be " + std::to_string(static_cast<int>(kAlpha[static_cast<std::size_t>(i)] * 180.0 / kPi)) +
                " deg for the spherical-wrist closed-form IK");
    cos_alpha_[static_cast<std::size_t>(i)] = std::round(std::cos(row.alpha));
    sin_alpha_[static_cast<std::size_t>(i)] = std::round(std::sin(row.alpha));
  }
  const auto& dh = p_.dh;
  require(dh[0].a >= 0.0, "a", 0, "must be >= 0");
  require(dh[1].a > 0.0, "a", 1, "must be > 0");
  require(dh[2].a >= 0.0, "a", 2, "must be >= 0");
  require(dh[1].d == 0.0, "d", 1, "must be 0 (planar elbow)");
  require(dh[2].d == 0.0, "d", 2, "must be 0 (planar elbow)");
  require(dh[3].d > 0.0, "d", 3, "must be > 0 (forearm length)");
  for (int i = 3; i < 6; ++i) require(dh[static_cast<std::size_t>(i)].a == 0.0, "a", i, "must be 0 (spherical wrist)");
  for (int i = 4; i < 6; ++i) require(dh[static_cast<std::size_t>(i)].d == 0.0, "d", i, "must be 0 (spherical wrist; the flange offset is separate)");
  require(std::isfinite(p_.flange_d) && p_.flange_d >= 0.0, "flange_d", -1, "flange offset must be finite and >= 0");

  const JointLimits& lim = p_.limits;
  for (int i = 0; i < 6; ++i) {
    require(std::isfinite(lim.lower[i]) && lim.lower[i] >= -3.0 * kPi, "lower", i, "must lie within [-540, 540] deg");
    require(std::isfinite(lim.upper[i]) && lim.upper[i] <= 3.0 * kPi, "upper", i, "must lie within [-540, 540] deg");
    require(lim.lower[i] < lim.upper[i], "lower", i, "lower limit must be below upper limit");
    require(std::isfinite(lim.margin[i]) && lim.margin[i] >= 0.0 && 2.0 * lim.margin[i] < lim.upper[i] - lim.lower[i],
            "margin", i, "margin must be >= 0 and leave a non-empty soft range");
  }

  forearm_length_ = std::hypot(dh[2].a, dh[3].d);
  beta_ = std::atan2(dh[3].d, dh[2].a);
  cos_beta_ = dh[2].a / forearm_length_;
  sin_beta_ = dh[3].d / forearm_length_;
}

}  // namespace isc
