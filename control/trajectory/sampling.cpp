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
  }
  grid.u[last] = 1.0;  // rounding must never leave the goal pose unsampled
  grid.weight[0] = 0.5 * h;
  grid.weight[last] = 0.5 * h;
  return true;
}

}  // namespace isc
