#pragma once
// The four used DOFs of the Virtuose handle (paper Sect. IV: three command DOFs and
// one along the trajectory; the other two are held by software).
#include <Eigen/Core>

namespace isc {

/// Number of used master DOFs, m in eq. (13)–(17).
inline constexpr int kMasterDofs = 4;

/// y_M, τ, ψ, ψ̄ on the used DOFs: entries 0–2 are translations of the handle (m, N),
/// entry 3 a rotation of the handle (rad, N·m).
using MasterVector = Eigen::Matrix<double, kMasterDofs, 1>;

}  // namespace isc
