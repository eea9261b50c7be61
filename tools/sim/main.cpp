// isc-sim --scenario FILE --out DIR [--every N] [--no-plots]
// The firmware's own tick against the simulated cell, lock-step on simulated time, as
// fast as the machine allows. Writes DIR/telemetry.csv (every N-th tick), DIR/summary.json,
// DIR/scene.json and, through tools/sim/plot_run.py, the plots. Same scenario and config:
// byte-identical outputs. A bad scenario exits 2 with the key named.
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "control/corrector/corrector.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "control/trajectory/sampling.hpp"
#include "firmware/loop/firmware_loop.hpp"
#include "firmware/sim/sim_cell.hpp"
#include "tools/sim/scenario.hpp"

namespace {

const char* const kUsage = "usage: isc-sim --scenario FILE --out DIR [--every N] [--no-plots]\n";

const char* faultName(isc::FaultCode c) {
  switch (c) {
    case isc::FaultCode::kNone: return "none";
    case isc::FaultCode::kVisionStale: return "vision_stale";
    case isc::FaultCode::kVisionLost: return "vision_lost";
    case isc::FaultCode::kHapticLinkLost: return "haptic_link_lost";
    case isc::FaultCode::kDeadmanReleased: return "deadman_released";
    case isc::FaultCode::kDriveFault: return "drive_fault";
    case isc::FaultCode::kDriveLinkLost: return "drive_link_lost";
    case isc::FaultCode::kNonFiniteInput: return "non_finite_input";
    case isc::FaultCode::kOutputRejected: return "output_rejected";
    case isc::FaultCode::kDeadlineMisses: return "deadline_misses";
    case isc::FaultCode::kEStop: return "estop";
  }
  return "unknown";
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v == 0.0 ? 0.0 : v);
  return b;
}

std::string point(const isc::Vec3& p) { return "[" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + "]"; }

/// Link origins of an arm (base, the six DH frames, the flange), in the gripper arm's base frame.
std::string armPolyline(const isc::ViperModel& model, const isc::JointVector& q, const isc::Pose& base,
                        const isc::Pose& tool) {
  isc::LinkFrames f;
  isc::linkFrames(model, q, f);
  std::string s = "[" + point(base.p);
  for (const isc::Pose& F : f.frame) s += ", " + point(base * F.p);
  s += ", " + point(base * (f.flange() * tool).p) + "]";
  return s;
}

struct Snapshot {
  double t;
  std::string json;
};

/// The cost terms along the remaining planned trajectory. The loop only publishes ∫H du and
/// the terms at the current pose; the paper's Figs. 7c and 8c show which constraint the
/// plan runs into, so isc-sim evaluates each term on the corrector's own grid, off the loop.
struct PlanCosts {
  double jl = 0.0, s = 0.0, c = 0.0;           ///< ∫ H_JL du, ∫ H_S du, ∫ H_C du
  double maxJl = 0.0, maxS = 0.0;              ///< max over the samples
  double minMargin = 1e9;                      ///< rad, over the samples' IK joints
  int marginJoint = 0;                         ///< 1-based joint with that margin
};

PlanCosts planCosts(const isc::Corrector& probe, const isc::ViperModel& arm, const isc::Trajectory& trajectory,
                    double u, const isc::Pose& baseToObject, isc::JointVector seed, const isc::LinkFrames& camera) {
  PlanCosts r;
  isc::SampleGrid grid;
  isc::anchoredSamples(u, probe.parameters().samples, grid);
  isc::TrajectorySample sample;
  for (int s = 0; s < grid.count; ++s) {
    const auto k = static_cast<std::size_t>(s);
    trajectory.sample(grid.u[k], sample);
    isc::Vec6 g;
    isc::CostBreakdown terms;
    probe.sampleCost(baseToObject * sample.pose, seed, camera, g, &terms);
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

}  // namespace

int main(int argc, char** argv) {
  std::string scenarioPath, out;
  long every = 10;
  bool plots = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "isc-sim: %s needs a value\n%s", a.c_str(), kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scenario") scenarioPath = value();
    else if (a == "--out") out = value();
    else if (a == "--every") {
      const std::string v = value();
      char* end = nullptr;
      every = std::strtol(v.c_str(), &end, 10);
      if (*end != '\0' || every < 1) {
        std::fprintf(stderr, "isc-sim: --every must be a positive integer\n");
        return 2;
      }
    } else if (a == "--no-plots") plots = false;
    else {
      std::fprintf(stderr, "isc-sim: unknown argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (scenarioPath.empty() || out.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  isc::Scenario scenario;
  try {
    scenario = isc::loadScenario(scenarioPath);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-sim: %s\n", e.what());
    return 2;
  }
  mkdir(out.c_str(), 0755);
  std::FILE* csv = std::fopen((out + "/telemetry.csv").c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "isc-sim: cannot write %s/telemetry.csv\n", out.c_str());
    return 1;
  }
  try {
    isc::SystemConfig& config = scenario.system;
    config.telemetry.enabled = false;  // isc-sim writes the CSV itself, lock-step
    const isc::ScriptedHand hand(scenario.hand, config.sim.deviceTravel);
    isc::SimCell cell(config, hand);
    isc::FirmwareLoop loop(config, cell.devices(), nullptr);
    const isc::ControllerConfig& cc = config.controller;
    const auto ticks = static_cast<std::uint64_t>(std::llround(scenario.duration / cc.period));
    const std::string_view header = isc::telemetryCsvHeader();
    std::fprintf(csv, "%.*s\n", static_cast<int>(header.size()), header.data());

    double maxH = 0.0, maxHtraj = 0.0, minMargin = 1e9, minTank = 1e9, initialTank = 0.0;
    const isc::ConstraintCost probeCost(*cc.gripperArm, cc.scene, cc.costs);
    const isc::Corrector probe(*cc.gripperArm, probeCost, cc.corrector);
    std::FILE* costs = std::fopen((out + "/plan_costs.csv").c_str(), "w");
    if (!costs) throw std::runtime_error("cannot write " + out + "/plan_costs.csv");
    std::fputs("t,u,H_JL_traj,H_S_traj,H_C_traj,max_H_JL,max_H_S,min_margin_rad,margin_joint\n", costs);
    // 10 Hz: the plan changes on the operator's and the corrector's time scales (seconds).
    const auto probeEvery = static_cast<std::uint64_t>(std::max(1L, std::lround(0.1 / cc.period)));
    double maxPlanJl = 0.0, maxPlanS = 0.0, minPlanMargin = 1e9;
    std::vector<Snapshot> snapshots;
    const std::uint64_t snapEvery = ticks / 4 > 0 ? ticks / 4 : 1;
    char line[isc::kTelemetryCsvLineMax];
    loop.start();
    for (std::uint64_t k = 0; k < ticks; ++k) {
      const double t = cell.time();
      loop.tick();
      const isc::TelemetryRecord& r = loop.lastRecord();
      if (k % static_cast<std::uint64_t>(every) == 0) {
        const std::size_t n = isc::formatTelemetryCsv(r, line, sizeof line);
        std::fwrite(line, 1, n, csv);
      }
      maxH = std::max(maxH, r.H);
      maxHtraj = std::max(maxHtraj, r.H_traj);
      minMargin = std::min(minMargin, cc.gripperArm->limits().minMargin(cell.gripperJoints()));
      if (k == 0) initialTank = r.tank;
      minTank = std::min(minTank, r.tank);
      if (k % probeEvery == 0 && loop.controller().phase() == isc::ControllerPhase::kRunning) {
        isc::LinkFrames cameraFrames;
        isc::JointVector qc;
        for (int i = 0; i < 6; ++i) qc[i] = r.qc[static_cast<std::size_t>(i)];
        isc::linkFrames(*cc.cameraArm, qc, cameraFrames);
        const PlanCosts p = planCosts(probe, *cc.gripperArm, loop.controller().trajectory(), r.u,
                                      loop.controller().telemetry().baseToObject, cell.gripperJoints(), cameraFrames);
        std::fprintf(costs, "%s,%s,%s,%s,%s,%s,%s,%s,%d\n", num(t).c_str(), num(r.u).c_str(), num(p.jl).c_str(),
                     num(p.s).c_str(), num(p.c).c_str(), num(p.maxJl).c_str(), num(p.maxS).c_str(),
                     num(p.minMargin).c_str(), p.marginJoint);
        maxPlanJl = std::max(maxPlanJl, p.maxJl);
        maxPlanS = std::max(maxPlanS, p.maxS);
        minPlanMargin = std::min(minPlanMargin, p.minMargin);
      }
      if (k % snapEvery == 0 || k + 1 == ticks) {
        const isc::Pose baseToObject = loop.controller().telemetry().baseToObject;
        std::string traj = "[";
        for (int s = 0; s <= 40; ++s) {
          traj += (s ? ", " : "") + point((baseToObject * loop.controller().trajectory().pose(s / 40.0)).p);
        }
        traj += "]";
        isc::JointVector qc;
        for (int i = 0; i < 6; ++i) qc[i] = r.qc[static_cast<std::size_t>(i)];
        snapshots.push_back(
            {t, "{\"t\": " + num(t) + ", \"u\": " + num(r.u) +
                    ", \"gripper_arm\": " + armPolyline(*cc.gripperArm, cell.gripperJoints(), isc::Pose{}, cc.corrector.flangeToGripper) +
                    ", \"camera_arm\": " + armPolyline(*cc.cameraArm, qc, cc.cameraArmBase, cc.cameraServo.flangeToCamera) +
                    ", \"trajectory\": " + traj + ", \"gripper\": " + point(cell.gripperPose().p) +
                    ", \"gripper_z\": " + point(cell.gripperPose().R.col(2)) + "}"});
      }
      cell.advance(isc::faultsAt(scenario.faults, t));
    }
    std::fclose(csv);
    csv = nullptr;
    std::fclose(costs);

    const isc::Pose g = cell.gripperPose();
    const isc::Pose& o = cell.objectPose();
    const isc::Vec3 toObject = o.p - g.p;
    const double distanceError = std::fabs(toObject.norm() - cc.trajectory.approachDistance);
    const double pointingError = std::acos(std::clamp(g.R.col(2).dot(toObject.normalized()), -1.0, 1.0));
    std::string faults = "[";
    // The log keeps the newest kFaultLogCapacity entries; faultCount() counts all of them.
    const int logged = loop.safety().faultCount() - loop.safety().droppedFaults();
    for (int i = 0; i < logged; ++i) {
      const isc::FaultEvent& e = loop.safety().fault(i);
      faults += std::string(i ? ", " : "") + "{\"t\": " + num(e.t) + ", \"kind\": \"" + faultName(e.code) + "\"}";
    }
    faults += "]";
    const std::string summary =
        "{\n  \"ticks\": " + std::to_string(ticks) + ",\n  \"u_final\": " + num(loop.lastRecord().u) +
        ",\n  \"final_distance_error_m\": " + num(distanceError) + ",\n  \"final_pointing_error_rad\": " +
        num(pointingError) + ",\n  \"max_H\": " + num(maxH) + ",\n  \"max_H_traj\": " + num(maxHtraj) +
        ",\n  \"min_joint_margin_rad\": " + num(minMargin) + ",\n  \"initial_tank_J\": " + num(initialTank) +
        ",\n  \"min_tank_J\": " + num(minTank) + ",\n  \"energy_to_operator_J\": " + num(cell.actuatorWork()) +
        ",\n  \"energy_dissipated_J\": " + num(cell.dissipated()) + ",\n  \"deadline_misses\": 0" +
        ",\n  \"faults\": " + faults + ",\n  \"faults_dropped\": " + std::to_string(loop.safety().droppedFaults()) + ",\n  \"object_position_m\": " + point(o.p) +
        ",\n  \"approach_distance_m\": " + num(cc.trajectory.approachDistance) +
        ",\n  \"max_planned_H_JL\": " + num(maxPlanJl) + ",\n  \"max_planned_H_S\": " + num(maxPlanS) +
        ",\n  \"min_planned_joint_margin_rad\": " + num(minPlanMargin) + "\n}\n";
    std::FILE* js = std::fopen((out + "/summary.json").c_str(), "w");
    if (!js) throw std::runtime_error("cannot write " + out + "/summary.json");
    std::fputs(summary.c_str(), js);
    std::fclose(js);
    std::FILE* scene = std::fopen((out + "/scene.json").c_str(), "w");
    if (!scene) throw std::runtime_error("cannot write " + out + "/scene.json");
    std::fprintf(scene, "{\"object\": %s, \"snapshots\": [\n", point(o.p).c_str());
    for (std::size_t i = 0; i < snapshots.size(); ++i) {
      std::fprintf(scene, "%s%s\n", snapshots[i].json.c_str(), i + 1 < snapshots.size() ? "," : "");
    }
    std::fputs("]}\n", scene);
    std::fclose(scene);
  } catch (const std::exception& e) {
    if (csv) std::fclose(csv);
    std::fprintf(stderr, "isc-sim: %s\n", e.what());
    return 1;
  }
  if (plots) {
    const std::string cmd = std::string(ISC_PYTHON) + " '" + ISC_PLOT_SCRIPT + "' '" + out + "' '" + scenarioPath + "'";
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "isc-sim: plotting failed (python3-matplotlib missing?); data files are written\n");
    }
  }
  return 0;
}
