#pragma once
// isc-kin: forward kinematics, Jacobian and inverse kinematics of the Viper model
// from the command line, for integrators' offline checks. The whole tool is this
// function, so tests drive it in-process.
#include <iosfwd>
#include <string>
#include <vector>

namespace isc::kin {

/// Exit codes: 0 ok, 1 a --batch line failed, 2 bad arguments (usage printed), 3 no IK solution within limits.
int run(const std::vector<std::string>& args, std::istream& in, std::ostream& out, std::ostream& err);

}  // namespace isc::kin
