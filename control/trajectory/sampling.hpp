#pragma once
// Samples u_s of the trajectory still to be travelled, [u_now, 1], with quadrature weights for
// the corrector's integrals ∫_{u_now}^1 (…) du of eq. (9)-(12).
#include <array>

#include "control/trajectory/trajectory_capacities.hpp"

namespace isc {

/// S samples u_s (dimensionless) and weights w_s with Σ w_s = 1 - u_now.
struct SampleGrid {
  int count = 0;  ///< S, in [2, kMaxSamples]
  std::array<double, kMaxSamples> u{};
  std::array<double, kMaxSamples> weight{};
  /// anchoredSamples: k when u_s is the fixed grid point k/(S-1) (u[s] is then bit for bit
  /// the same double for every u_now), -1 for u_now itself. uniformSamples: -1.
  std::array<int, kMaxSamples> gridIndex{};
};

/// S evenly spaced samples over [u_now, 1] (both ends included) with trapezoid weights: the
/// integrands are only piecewise smooth in u (the basis is C² across knots, the IK-based cost
/// need not be), where Simpson's rule would gain nothing. u_now is clamped to [0, 1]; false and
/// grid.count = 0 when S is outside [2, kMaxSamples].
bool uniformSamples(double uNow, int sampleCount, SampleGrid& grid) noexcept;

/// u_now followed by the points of the FIXED grid k/(S-1) that lie beyond it, with
/// trapezoid weights (Σ w = 1 - u_now, at most S samples, at least 2). As u advances the
/// samples stay put instead of sliding with u_now, so a narrow cost bump between two
/// grid points does not alias into a jittering integral and a jittering cue.
bool anchoredSamples(double uNow, int sampleCount, SampleGrid& grid) noexcept;

}  // namespace isc
