// isc-sim --scenario FILE --out DIR [--every N] [--no-plots] [--animate]
// The firmware's own tick against the simulated cell, lock-step on simulated time, as
// fast as the machine allows. Writes DIR/telemetry.csv (every N-th tick), DIR/summary.json,
// DIR/scene.json, DIR/plan_costs.csv, DIR/scene.csv and, through plot_run.py, the plots
// (and with --animate the animation). Same scenario and config: byte-identical telemetry,
// scene and plan files (summary.json differs only in started_utc and the host's timing).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/robot/viper_kinematics.hpp"
#include "firmware/loop/firmware_loop.hpp"
#include "firmware/runtime/provenance.hpp"
#include "firmware/simulated_loop.hpp"
#include "tools/common/cell_pose.hpp"
#include "tools/common/command_line.hpp"
#include "tools/common/output_file.hpp"
#include "tools/common/run_events.hpp"
#include "tools/common/scene_json.hpp"
#include "tools/common/spawn.hpp"
#include "tools/sim/plan_costs.hpp"
#include "tools/sim/scenario.hpp"
#include "tools/sim/scene_rows.hpp"
#ifdef ISC_HAVE_VISP
#include "tools/sim/visp_vision.hpp"
#endif

namespace {

using Json = nlohmann::ordered_json;

const char* const kFooter =
    "Exit codes: 0 every output written (and the plots, unless --no-plots); 1 a run or output failed\n"
    "(the file and the reason on stderr), or plotting failed; 2 bad arguments or a bad scenario (the\n"
    "key named). Outputs: telemetry.csv, summary.json, scene.json, plan_costs.csv, scene.csv,\n"
    "commands_cues_costs.png, scene.png, joints.png, haptics.png, image_plane.png and, with --animate,\n"
    "run.mp4 (run.gif without ffmpeg) (docs/simulation.md).";

Json point(const isc::Vec3& p) { return Json::array({p.x(), p.y(), p.z()}); }

Json polyline(const isc::tools::ArmPoints& points) {
  Json line = Json::array();
  for (const isc::Vec3& p : points) line.push_back(point(p));
  return line;
}

isc::JointVector cameraJoints(const isc::TelemetryRecord& r) {
  isc::JointVector qc;
  for (int i = 0; i < 6; ++i) qc[i] = r.qc[static_cast<std::size_t>(i)];
  return qc;
}

std::string number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v == 0.0 ? 0.0 : v);
  return b;
}

/// A value that has a minimum only once something was seen: null otherwise, never a sentinel.
struct Minimum {
  std::optional<double> value;
  void add(double v) { value = value ? std::min(*value, v) : v; }
  Json json() const { return value ? Json(*value) : Json(nullptr); }
};

/// The plot script: installed beside the executable (PREFIX/bin → PREFIX/share/isc) first,
/// then the source tree this binary was built from.
std::string plotScript() {
  const std::string dir = isc::tools::executableDirectory();
  return isc::tools::firstReadable({dir.empty() ? "" : dir + "/../share/isc/plot_run.py", ISC_PLOT_SCRIPT});
}

int runPlots(const std::string& out, const std::string& scenarioPath, bool animate) {
  const std::string script = plotScript();
  if (script.empty()) {
    std::fprintf(stderr, "isc-sim: plotting failed: plot_run.py found neither in share/isc/ nor in %s "
                         "(--no-plots to skip)\n", ISC_PLOT_SCRIPT);
    return isc::cli::kExitFailure;
  }
  try {
    std::vector<std::string> argv{ISC_PYTHON, script, out, scenarioPath};
    if (animate) argv.push_back("--animate");
    const int status = isc::tools::runProgram(argv);
    if (status == 0) return isc::cli::kExitOk;
    std::fprintf(stderr, "isc-sim: plotting failed (%s %s exited %d; python3-matplotlib missing?); the data "
                         "files are written (--no-plots to skip)\n", ISC_PYTHON, script.c_str(), status);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-sim: plotting failed: %s\n", e.what());
  }
  return isc::cli::kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The firmware's own tick against the simulated cell, lock-step on simulated time."};
  isc::cli::configure(app, "isc-sim", kFooter);
  std::string scenarioPath, out;
  long every = 10;
  bool noPlots = false;
  app.add_option("--scenario", scenarioPath, "Scenario (TOML, docs/simulation.md)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "Output directory (every missing level is created)")->required();
  app.add_option("--every", every, "Keep every N-th tick in telemetry.csv (default 10)")->check(isc::cli::atLeast(1));
  bool animate = false;
  app.add_flag("--no-plots", noPlots, "Write the data files only");
  app.add_flag("--animate", animate, "Also animate the run: run.mp4 through ffmpeg, run.gif without it")
      ->excludes("--no-plots");
  if (const auto code = isc::cli::parse(app, argc, argv)) return *code;

  isc::Scenario scenario;
#ifdef ISC_HAVE_VISP
  std::unique_ptr<isc::VispVisionTracker> visp;  // [vision] source = "visp"
#endif
  try {
    scenario = isc::loadScenario(scenarioPath);
    for (const isc::FaultWindow& f : scenario.faults) {
      if (isc::benchOnly(f.kind)) {
        throw std::runtime_error(scenarioPath + ": fault.kind: \"" + f.name +
                                 "\" is applied on the wire by the bench (isc-cell, tools/run-bench), not by isc-sim");
      }
    }
#ifdef ISC_HAVE_VISP
    // Loaded now, so a bad tracker configuration is a bad input (exit 2) naming its key.
    if (scenario.vision == isc::VisionSource::kVisp) visp = std::make_unique<isc::VispVisionTracker>(scenario.trackerConfig);
#else
    if (scenario.vision == isc::VisionSource::kVisp) {
      throw std::runtime_error(scenarioPath + ": vision.source: \"visp\" needs an isc-sim built with ViSP "
                               "(tools/bootstrap installs libvisp-dev and libapriltag-dev)");
    }
#endif
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-sim: %s\n", e.what());
    return isc::cli::kExitUsage;
  }
  try {
    isc::tools::makeDirectories(out);
    const isc::Provenance provenance = isc::makeProvenance(scenario.system.sourceText, scenario.text);
    isc::tools::OutputFile csv(out + "/telemetry.csv");
    isc::tools::OutputFile costs(out + "/plan_costs.csv");
    isc::tools::OutputFile sceneRows(out + "/scene.csv");
    isc::tools::OutputFile device(out + "/device.csv");
    isc::SystemConfig& config = scenario.system;
    const isc::sim::ScriptedHand hand(scenario.hand, config.sim.deviceTravel);
    isc::SimulatedLoop sim(config, hand);
#ifdef ISC_HAVE_VISP
    if (visp) sim.cell().setVisionTracker(visp.get());
#endif
    isc::FirmwareLoop& loop = sim.loop();
    const isc::sim::SimCell& cell = sim.cell();
    const isc::ControllerConfig& cc = config.controller;
    const auto ticks = static_cast<std::uint64_t>(std::llround(scenario.duration / cc.period));
    const std::string_view header = isc::telemetryCsvHeader();
    csv.write(header);
    csv.write("\n");
    // The device's own port, one row per period of the cell (every N-th): the ground truth
    // behind the haptic link (docs/simulation.md, "device.csv").
    device.write("t,y_1,y_2,y_3,y_4,tau_1,tau_2,tau_3,tau_4,psibar_1,psibar_2,psibar_3,psibar_4,tank,W,command_fresh\n");
    std::uint64_t advances = 0;
    double deviceMinTank = std::numeric_limits<double>::infinity();
    double maxRoundTrip = -1.0;
    auto advance = [&](const isc::sim::SimFaults& faults) {
      const double at = cell.time();
      sim.advanceCell(faults);
      const isc::sim::SimDeviceSample& d = cell.deviceSample();
      deviceMinTank = std::min(deviceMinTank, d.reservoir);
      if (advances++ % static_cast<std::uint64_t>(every) != 0) return;
      std::string row = number(at);
      for (const isc::MasterVector* v : {&d.y, &d.tau, &d.psiBar}) {
        for (int i = 0; i < isc::kMasterDofs; ++i) row += "," + number((*v)[i]);
      }
      row += "," + number(d.reservoir) + "," + number(d.work) + "," + (d.commandFresh ? "1" : "0") + "\n";
      device.write(row);
    };

    double maxH = 0.0, maxHtraj = 0.0, initialTank = 0.0;
    std::optional<isc::Pose> originalGoal;
    Minimum minMargin, minTank, minPlanMargin;
    const isc::ConstraintCost probeCost(cc.gripperArm->limits(), cc.scene, cc.costs);
    const isc::CorrectorModel probe(*cc.gripperArm, probeCost, cc.corrector);
    costs.write("t,u,H_JL_traj,H_S_traj,H_C_traj,max_H_JL,max_H_S,min_margin_rad,margin_joint\n");
    sceneRows.write(isc::tools::sceneCsvHeader(loop.controller().trajectory().controlPointCount(),
                                                 cc.scene.shape_count) + "\n");
    isc::tools::RunEventDetector events;
    // 10 Hz: the plan changes on the operator's and the corrector's time scales (seconds).
    const auto probeEvery = static_cast<std::uint64_t>(std::max(1L, std::lround(0.1 / cc.period)));
    double maxPlanJl = 0.0, maxPlanS = 0.0;
    Json snapshots = Json::array();
    const std::uint64_t snapEvery = ticks / 4 > 0 ? ticks / 4 : 1;
    char line[isc::kTelemetryCsvLineMax];
    loop.start();
    std::uint64_t overPeriod = 0;
    double maxComputeUs = 0.0;
    const double periodUs = cc.period * 1e6;
    for (std::uint64_t k = 0; k < ticks; ++k) {
      isc::TickTiming timing;
      if (const double stall = isc::stallStartingAt(scenario.faults, cell.time(), cc.period); stall > 0.0) {
        // The firmware's process stopped: the world goes on without a tick, and the next tick
        // is told how many periods it missed, as the real-time runner would.
        const auto missed = static_cast<std::uint64_t>(std::llround(stall / cc.period));
        for (std::uint64_t m = 0; m < missed && k < ticks; ++m, ++k) advance(isc::faultsAt(scenario.faults, cell.time()));
        if (k >= ticks) break;
        timing.missedPeriods = missed;
      }
      const double t = cell.time();
      const auto computeStart = std::chrono::steady_clock::now();
      loop.tick(timing);
      const double computeUs =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - computeStart).count();
      maxComputeUs = std::max(maxComputeUs, computeUs);
      overPeriod += computeUs > periodUs ? 1 : 0;
      const isc::TelemetryRecord& r = loop.lastRecord();
      if (k % static_cast<std::uint64_t>(every) == 0) {
        const std::size_t n = isc::formatTelemetryCsv(r, line, sizeof line);
        csv.write({line, n});
      }
      events.add(r.t, r.H_traj, r.f, r.fault);
      // The pre-grasp pose as first planned (object frame): the corrector may move the goal
      // along its sphere, so the final error is also reported against this one.
      if (!originalGoal && loop.controller().phase() == isc::ControllerPhase::kRunning) {
        originalGoal = loop.controller().trajectory().pose(1.0);
      }
      maxH = std::max(maxH, r.H);
      maxHtraj = std::max(maxHtraj, r.H_traj);
      minMargin.add(cc.gripperArm->limits().minMargin(cell.gripperJoints()));
      if (k == 0) initialTank = r.tank;
      minTank.add(r.tank);
      if (k % probeEvery == 0 && loop.controller().phase() == isc::ControllerPhase::kRunning) {
        isc::LinkFrames cameraFrames;
        isc::linkFrames(*cc.cameraArm, cameraJoints(r), cameraFrames);
        const isc::PlanCosts p = isc::planCosts(probe, *cc.gripperArm, loop.controller().trajectory(), r.u,
                                                loop.controller().telemetry().baseToObject, cell.gripperJoints(),
                                                cameraFrames);
        costs.write(number(t) + "," + number(r.u) + "," + number(p.jl) + "," + number(p.s) + "," + number(p.c) +
                    "," + number(p.maxJl) + "," + number(p.maxS) + "," + number(p.minMargin) + "," +
                    std::to_string(p.marginJoint) + "\n");
        maxPlanJl = std::max(maxPlanJl, p.maxJl);
        maxPlanS = std::max(maxPlanS, p.maxS);
        minPlanMargin.add(p.minMargin);
        sceneRows.write(isc::tools::sceneCsvRow(cc, r, loop.controller().trajectory(),
                                                loop.controller().telemetry().baseToObject, cell.objectPose()));
      }
      if (k % snapEvery == 0 || k + 1 == ticks) {
        const isc::Pose baseToObject = loop.controller().telemetry().baseToObject;
        Json traj = Json::array();
        for (int s = 0; s <= 40; ++s) traj.push_back(point((baseToObject * loop.controller().trajectory().pose(s / 40.0)).p));
        Json snap;
        snap["t"] = t;
        snap["u"] = r.u;
        const isc::tools::CellPose arms = isc::tools::cellPose(cc, cell.gripperJoints(), cameraJoints(r));
        snap["gripper_arm"] = polyline(arms.gripperArm);
        snap["camera_arm"] = polyline(arms.cameraArm);
        snap["trajectory"] = std::move(traj);
        snap["gripper"] = point(cell.gripperPose().p);
        snap["gripper_z"] = point(cell.gripperPose().R.col(2));
        snapshots.push_back(std::move(snap));
      }
      maxRoundTrip = std::max(maxRoundTrip, cell.measuredRoundTrip());
      advance(isc::faultsAt(scenario.faults, t));
      if (!csv.ok() || !costs.ok() || !sceneRows.ok() || !device.ok()) break;  // reported below, with the file's name
    }
    if (!csv.close()) throw std::runtime_error(csv.error());
    if (!costs.close()) throw std::runtime_error(costs.error());
    if (!sceneRows.close()) throw std::runtime_error(sceneRows.error());
    if (!device.close()) throw std::runtime_error(device.error());

    const isc::Pose g = cell.gripperPose();
    const isc::Pose& o = cell.objectPose();
    const isc::Vec3 toObject = o.p - g.p;
    const double distanceError = std::fabs(toObject.norm() - cc.trajectory.approachDistance);
    const double pointingError = std::acos(std::clamp(g.R.col(2).dot(toObject.normalized()), -1.0, 1.0));
    Json faults = Json::array();
    // The log keeps the newest kFaultLogCapacity entries; faultCount() counts all of them.
    const int logged = loop.safety().faultCount() - loop.safety().droppedFaults();
    for (int i = 0; i < logged; ++i) {
      const isc::FaultEvent& e = loop.safety().fault(i);
      faults.push_back(Json{{"t", e.t}, {"kind", isc::faultName(e.code)}});
    }
    Json summary;
    summary["ticks"] = ticks;
    summary["u_final"] = loop.lastRecord().u;
    summary["final_distance_error_m"] = distanceError;
    summary["final_pointing_error_rad"] = pointingError;
    // Against the pre-grasp pose first planned, and how far the corrector moved the goal
    // (null when no trajectory was ever planned).
    summary["final_error_to_original_goal_m"] = nullptr;
    summary["final_error_to_original_goal_rad"] = nullptr;
    summary["goal_drift_m"] = nullptr;
    summary["goal_drift_rad"] = nullptr;
    if (originalGoal) {
      const isc::Pose inObject = o.inverse() * g;  // the true final gripper, in the object's frame
      const isc::Pose goal = loop.controller().trajectory().pose(1.0);
      auto angle = [](const isc::Mat3& a, const isc::Mat3& b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); };
      summary["final_error_to_original_goal_m"] = (inObject.p - originalGoal->p).norm();
      summary["final_error_to_original_goal_rad"] = angle(originalGoal->R, inObject.R);
      summary["goal_drift_m"] = (goal.p - originalGoal->p).norm();
      summary["goal_drift_rad"] = angle(originalGoal->R, goal.R);
    }
    summary["max_H"] = maxH;
    summary["max_H_traj"] = maxHtraj;
    summary["min_joint_margin_rad"] = minMargin.json();
    summary["initial_tank_J"] = initialTank;
    summary["min_tank_J"] = minTank.json();
    summary["energy_to_operator_J"] = cell.actuatorWork();
    summary["energy_dissipated_J"] = cell.dissipated();
    // Where the coupling ran, and the link as the firmware saw it (docs/haptics.md).
    summary["haptic_coupling"] = cc.couplingAtDevice ? "device" : "firmware";
    summary["device_min_tank_J"] = cc.couplingAtDevice && advances > 0 ? Json(deviceMinTank) : Json(nullptr);
    summary["max_haptic_round_trip_ms"] = maxRoundTrip >= 0.0 ? Json(maxRoundTrip * 1e3) : Json(nullptr);
    summary["haptic_commands_dropped"] = cell.commandsDropped();
    summary["haptic_states_dropped"] = cell.statesDropped();
    // Who measured the camera's view ([vision] source), and with ViSP how often a body was lost.
    summary["vision_source"] = scenario.vision == isc::VisionSource::kVisp ? "visp" : "ideal";
#ifdef ISC_HAVE_VISP
    if (visp) {
      summary["vision_frames"] = visp->frames();
      summary["vision_object_lost_frames"] = visp->objectLost();
      summary["vision_gripper_lost_frames"] = visp->gripperLost();
    }
#endif
    // Lock-step has no deadline: late ticks are not measured here, so the key (a contract,
    // kept) is null rather than a 0 that would read as "none happened". What can be counted
    // is: stalls injected by the scenario (missed_periods) and ticks whose compute took longer
    // than the period on this host (compute_over_period_ticks, the one thing here, with
    // max_tick_compute_us, that differs between runs).
    summary["deadline_misses"] = Json(nullptr);
    summary["missed_periods"] = loop.missedPeriods();
    summary["compute_over_period_ticks"] = overPeriod;
    summary["max_tick_compute_us"] = maxComputeUs;
    summary["faults"] = std::move(faults);
    summary["faults_dropped"] = loop.safety().droppedFaults();
    summary["object_position_m"] = point(o.p);
    summary["approach_distance_m"] = cc.trajectory.approachDistance;
    summary["max_planned_H_JL"] = maxPlanJl;
    summary["max_planned_H_S"] = maxPlanS;
    summary["min_planned_joint_margin_rad"] = minPlanMargin.json();
    summary["isc_version"] = provenance.iscVersion;
    summary["git_commit"] = provenance.gitCommit;
    summary["cpu_level"] = provenance.cpuLevel;
    summary["scenario_sha256"] = provenance.scenarioSha256;
    summary["system_config_sha256"] = provenance.systemConfigSha256;
    summary["started_utc"] = provenance.startedUtc;
    isc::tools::writeWholeFile(out + "/summary.json", summary.dump(2) + "\n");
    Json scene;
    scene["object"] = point(o.p);
    scene["snapshots"] = std::move(snapshots);
    // Added keys (the ones above are unchanged): the geometry the pictures and isc-view draw.
    scene["object_pose"] = isc::tools::poseJson(o);
    const Json geometry = isc::tools::cellGeometryJson(cc, isc::sim::kHalfFieldOfView);
    for (auto it = geometry.begin(); it != geometry.end(); ++it) scene[it.key()] = it.value();
    scene["control_points"] = loop.controller().trajectory().controlPointCount();
    Json eventList = Json::array();
    for (const isc::tools::RunEvent& e : events.events()) {
      eventList.push_back(Json{{"t", e.t}, {"kind", e.kind}, {"category", e.category}, {"value", e.value}});
    }
    scene["events"] = std::move(eventList);
    isc::tools::writeWholeFile(out + "/scene.json", scene.dump(1) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-sim: %s\n", e.what());
    return isc::cli::kExitFailure;
  }
  return noPlots ? isc::cli::kExitOk : runPlots(out, scenarioPath, animate);
}
