#include "tools/kin/kin_cli.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>

#include "control/robot/viper_ik.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "firmware/config/robot_config.hpp"
#include "tools/common/command_line.hpp"

namespace isc::kin {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitUsage = 2;
constexpr int kExitNoSolution = 3;

constexpr int kExitBatchFailed = 1;

const char* const kRequests =
    "Requests (one on the command line, or one per line on stdin with --batch):\n"
    "  fk Q1 Q2 Q3 Q4 Q5 Q6                          flange pose: x y z qw qx qy qz (qw >= 0)\n"
    "  jac Q1 Q2 Q3 Q4 Q5 Q6                         the 36 entries of the flange's geometric Jacobian,\n"
    "                                                row-major (rows vx vy vz wx wy wz)\n"
    "  ik X Y Z QW QX QY QZ [--near Q1 Q2 Q3 Q4 Q5 Q6]  the nearest solution within the joint limits\n"
    "Angles in rad, lengths in m, numbers printed with 17 significant digits.\n"
    "Exit codes: 0 ok; 1 --batch: at least one line failed (each answered 'error: ...'); 2 bad\n"
    "arguments or robot file; 3 no IK solution within the joint limits.";

std::string usage() {
  return "usage: isc-kin [--config ROBOT.toml] fk|jac|ik ... | --batch\n" + std::string(kRequests) + "\n";
}

/// A request that cannot be answered; `code` is the exit code it maps to.
struct RequestError {
  int code;
  std::string message;
};

/// Numbers separated by single spaces, 17 significant digits (round-trips a double).
template <typename Range>
std::string joinNumbers(const Range& values) {
  std::string line;
  char buf[40];
  for (const double v : values) {
    std::snprintf(buf, sizeof buf, "%.17g", v == 0.0 ? 0.0 : v);  // no "-0"
    if (!line.empty()) line.push_back(' ');
    line.append(buf);
  }
  return line;
}

double parseNumber(const std::string& token, const char* what) {
  const char* begin = token.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (token.empty() || end != begin + token.size() || !std::isfinite(v)) {
    throw RequestError{kExitUsage, std::string("invalid ") + what + " '" + token + "'"};
  }
  return v;
}

JointVector parseJoints(const std::vector<std::string>& t, std::size_t from) {
  if (t.size() < from + 6) throw RequestError{kExitUsage, "expected 6 joint angles"};
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = parseNumber(t[from + static_cast<std::size_t>(i)], "joint angle");
  return q;
}

std::string answerFk(const ViperModel& model, const std::vector<std::string>& t) {
  if (t.size() != 7) throw RequestError{kExitUsage, "fk takes exactly 6 joint angles"};
  const Pose T = flangePose(model, parseJoints(t, 1));
  Quat q(T.R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double v[] = {T.p.x(), T.p.y(), T.p.z(), q.w(), q.x(), q.y(), q.z()};
  return joinNumbers(v);
}

std::string answerJac(const ViperModel& model, const std::vector<std::string>& t) {
  if (t.size() != 7) throw RequestError{kExitUsage, "jac takes exactly 6 joint angles"};
  const Mat6 J = flangeJacobian(model, parseJoints(t, 1));
  const Eigen::Matrix<double, 6, 6, Eigen::RowMajor> rowMajor = J;
  return joinNumbers(std::span<const double>(rowMajor.data(), 36));
}

std::string answerIk(const ViperModel& model, const std::vector<std::string>& t) {
  JointVector near = JointVector::Zero();
  if (t.size() == 15 && t[8] == "--near") {
    near = parseJoints(t, 9);
  } else if (t.size() != 8) {
    throw RequestError{kExitUsage, "ik takes X Y Z QW QX QY QZ [--near Q1 ... Q6]"};
  }
  Vec3 p;
  for (int i = 0; i < 3; ++i) p[i] = parseNumber(t[1 + static_cast<std::size_t>(i)], "position");
  Quat q(parseNumber(t[4], "quaternion"), parseNumber(t[5], "quaternion"), parseNumber(t[6], "quaternion"),
         parseNumber(t[7], "quaternion"));
  // Accept the rounding of a printed quaternion, not an arbitrary 4-vector.
  if (std::fabs(q.norm() - 1.0) > 1e-6) throw RequestError{kExitUsage, "quaternion is not unit (|q| must be 1 within 1e-6)"};
  q.normalize();
  JointVector solution;
  const IkStatus status = solveIkNearest(model, Pose{q.toRotationMatrix(), p}, near, solution);
  if (status != IkStatus::kOk) throw RequestError{kExitNoSolution, toString(status)};
  return joinNumbers(std::span<const double>(solution.data(), 6));
}

std::string answer(const ViperModel& model, const std::vector<std::string>& t) {
  if (t.empty()) throw RequestError{kExitUsage, "empty request"};
  if (t[0] == "fk") return answerFk(model, t);
  if (t[0] == "jac") return answerJac(model, t);
  if (t[0] == "ik") return answerIk(model, t);
  throw RequestError{kExitUsage, "unknown request '" + t[0] + "' (fk, jac or ik)"};
}

std::vector<std::string> split(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> t;
  for (std::string w; s >> w;) t.push_back(w);
  return t;
}

}  // namespace

int run(const std::vector<std::string>& argsIn, std::istream& in, std::ostream& out, std::ostream& err) {
  CLI::App app{"Viper kinematics for offline checks: forward kinematics, Jacobian, inverse kinematics."};
  cli::configure(app, "isc-kin", kRequests);
  std::string configPath;
  bool batch = false;
  app.add_option("--config", configPath, "Robot model (TOML) instead of the embedded Viper S850");
  app.add_flag("--batch", batch, "Answer one request per line of stdin, one answer line each");
  // Everything from the request's name on is the request: its own grammar, shared with --batch.
  app.prefix_command();
  if (const auto code = cli::parse(app, argsIn, out, err)) return *code;
  const std::vector<std::string> args = app.remaining();
  if (batch == !args.empty()) {
    err << "isc-kin: " << (batch ? "--batch takes no request on the command line" : "no request given") << "\n"
        << usage();
    return kExitUsage;
  }
  std::optional<ViperModel> model;
  try {
    model.emplace(configPath.empty() ? defaultViperModel() : loadViperModel(configPath));
  } catch (const std::exception& e) {
    err << "isc-kin: " << e.what() << "\n";
    return kExitUsage;
  }

  if (batch) {
    int failed = 0;
    for (std::string line; std::getline(in, line);) {
      try {
        out << answer(*model, split(line)) << "\n";
      } catch (const RequestError& e) {
        out << "error: " << e.message << "\n";
        ++failed;
      }
    }
    out.flush();
    if (failed > 0) err << "isc-kin: " << failed << " request" << (failed > 1 ? "s" : "") << " failed\n";
    return failed > 0 ? kExitBatchFailed : kExitOk;
  }
  try {
    out << answer(*model, args) << "\n";
    return kExitOk;
  } catch (const RequestError& e) {
    err << "isc-kin: " << e.message << "\n";
    if (e.code == kExitUsage) err << usage();
    return e.code;
  }
}

}  // namespace isc::kin
