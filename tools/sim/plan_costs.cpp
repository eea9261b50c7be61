#include "tools/sim/plan_costs.hpp"

#include <algorithm>
#include <limits>

#include "control/trajectory/sampling.hpp"

namespace isc {

PlanCosts planCosts(const CorrectorModel& probe, const ViperModel& arm, const Trajectory& trajectory, double u,
                    const Pose& baseToObject, JointVector seed, const LinkFrames& camera) {
  PlanCosts r;
  r.minMargin = std::numeric_limits<double>::infinity();
  SampleGrid grid;
  anchoredSamples(u, probe.parameters().samples, grid);
  TrajectorySample sample;
  for (int s = 0; s < grid.count; ++s) {
    const auto k = static_cast<std::size_t>(s);
    trajectory.sample(grid.u[k], sample);
    Vec6 g;
    SampleWorkspace ws;
    probe.sampleCost(baseToObject * sample.pose, seed, camera, g, ws);
    const CostBreakdown& terms = ws.terms;
    r.jl += grid.weight[k] * terms.H_JL;
    r.s += grid.weight[k] * terms.H_S;
    r.c += grid.weight[k] * terms.H_C;
    r.maxJl = std::max(r.maxJl, terms.H_JL);
    r.maxS = std::max(r.maxS, terms.H_S);
    for (int j = 0; j < 6; ++j) {
      const double m = std::min(seed[j] - arm.limits().lower[j], arm.limits().upper[j] - seed[j]);
      if (m < r.minMargin) {
        r.minMargin = m;
        r.marginJoint = j + 1;
      }
    }
  }
  return r;
}

}  // namespace isc
