#include "control/trajectory/sampling.hpp"

namespace isc {

bool uniformSamples(double uNow, int sampleCount, SampleGrid& grid) noexcept {
  if (sampleCount < 2 || sampleCount > kMaxSamples) {
    grid.count = 0;
    return false;
  }
  const double u0 = !(uNow > 0.0) ? 0.0 : (uNow < 1.0 ? uNow : 1.0);
  const double length = 1.0 - u0;
  const double h = length / static_cast<double>(sampleCount - 1);
  grid.count = sampleCount;
  const auto last = static_cast<std::size_t>(sampleCount - 1);
  for (std::size_t s = 0; s <= last; ++s) {
    grid.u[s] = u0 + static_cast<double>(s) * h;
    grid.weight[s] = h;
    grid.gridIndex[s] = -1;
  }
  grid.u[last] = 1.0;  // rounding must never leave the goal pose unsampled
  grid.weight[0] = 0.5 * h;
  grid.weight[last] = 0.5 * h;
  return true;
}

}  // namespace isc

namespace isc {

bool anchoredSamples(double uNow, int sampleCount, SampleGrid& grid) noexcept {
  if (sampleCount < 2 || sampleCount > kMaxSamples) {
    grid.count = 0;
    return false;
  }
  const double u0 = !(uNow > 0.0) ? 0.0 : (uNow < 1.0 ? uNow : 1.0);
  const double h = 1.0 / static_cast<double>(sampleCount - 1);
  // u_now, then the fixed points k h beyond it (at least h/4 beyond, so the first
  // interval never degenerates), ending at 1.
  grid.u[0] = u0;
  grid.gridIndex[0] = u0 == 0.0 ? 0 : -1;
  int n = 1;
  for (int k = 1; k < sampleCount; ++k) {
    const double uk = k == sampleCount - 1 ? 1.0 : static_cast<double>(k) * h;
    if (uk > u0 + 0.25 * h) {
      grid.u[static_cast<std::size_t>(n)] = uk;
      grid.gridIndex[static_cast<std::size_t>(n++)] = k;
    }
  }
  if (n == 1) {  // u_now at (or within h/4 of) the goal
    grid.u[1] = 1.0;
    grid.gridIndex[1] = sampleCount - 1;
    n = 2;
  }
  grid.count = n;
  for (int s = 0; s < n; ++s) {
    const double left = s > 0 ? grid.u[static_cast<std::size_t>(s)] - grid.u[static_cast<std::size_t>(s - 1)] : 0.0;
    const double right = s + 1 < n ? grid.u[static_cast<std::size_t>(s + 1)] - grid.u[static_cast<std::size_t>(s)] : 0.0;
    grid.weight[static_cast<std::size_t>(s)] = 0.5 * (left + right);
  }
  return true;
}

}  // namespace isc
