#include "firmware/loop/phase_timer.hpp"

#include <time.h>

namespace isc {

const char* phaseName(TickPhase phase) noexcept {
  switch (phase) {
    case TickPhase::kHalRead: return "hal_read";
    case TickPhase::kInputChecks: return "input_checks";
    case TickPhase::kEstimation: return "estimation";
    case TickPhase::kOperatorCommand: return "operator_command";
    case TickPhase::kTrajectoryEdit: return "trajectory_edit";
    case TickPhase::kCorrector: return "corrector";
    case TickPhase::kCuesPspm: return "cues_pspm";
    case TickPhase::kCameraArm: return "camera_arm";
    case TickPhase::kGripperArm: return "gripper_arm_command";
    case TickPhase::kOutputChecks: return "output_checks";
    case TickPhase::kHalWrite: return "hal_write";
    case TickPhase::kTelemetry: return "telemetry";
    case TickPhase::kCount: break;
  }
  return "?";
}

std::int64_t monotonicNanoseconds() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace isc
