#pragma once
#include "control/math/types.hpp"

namespace isc {

/// One constraint cost H(q) of eq. (18) (dimensionless) and its gradient dH/dq (1/rad).
struct CostValue {
  double H = 0.0;
  JointVector gradient = JointVector::Zero();
};

}  // namespace isc
