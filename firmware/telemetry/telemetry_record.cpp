#include "firmware/telemetry/telemetry_record.hpp"

#include <cstdio>

namespace isc {

const char* faultName(FaultCode c) noexcept {
  switch (c) {
    case FaultCode::kNone: return "none";
    case FaultCode::kVisionStale: return "vision_stale";
    case FaultCode::kVisionLost: return "vision_lost";
    case FaultCode::kHapticLinkLost: return "haptic_link_lost";
    case FaultCode::kDeadmanReleased: return "deadman_released";
    case FaultCode::kDriveFault: return "drive_fault";
    case FaultCode::kDriveLinkLost: return "drive_link_lost";
    case FaultCode::kNonFiniteInput: return "non_finite_input";
    case FaultCode::kOutputRejected: return "output_rejected";
    case FaultCode::kDeadlineMisses: return "deadline_misses";
    case FaultCode::kEStop: return "estop";
    case FaultCode::kLoopStall: return "loop_stall";
    case FaultCode::kVisionBadTimestamp: return "vision_bad_timestamp";
    case FaultCode::kHapticDelay: return "haptic_delay";
    case FaultCode::kWriteFailed: return "write_failed";
    case FaultCode::kVisionUntrusted: return "vision_untrusted";
    case FaultCode::kTelemetryLost: return "telemetry_lost";
    case FaultCode::kDriveDelay: return "drive_delay";
  }
  return "unknown";
}

std::string_view telemetryCsvHeader() noexcept {
  return "t,u,lambda_1,lambda_2,lambda_3,lambda_u,f_1,f_2,f_3,H,H_JL,H_S,H_C,H_traj,"
         "q_1,q_2,q_3,q_4,q_5,q_6,qcmd_1,qcmd_2,qcmd_3,qcmd_4,qcmd_5,qcmd_6,"
         "qc_1,qc_2,qc_3,qc_4,qc_5,qc_6,y_1,y_2,y_3,y_4,tau_1,tau_2,tau_3,tau_4,"
         "psi_1,psi_2,psi_3,psibar_1,psibar_2,psibar_3,tank,"
         "grip_x,grip_y,grip_z,grip_qw,grip_qx,grip_qy,grip_qz,fault,vision_age_ms,"
         "deadline_misses,missed_periods,"
         "img_g_x,img_g_y,img_o_x,img_o_y,img_mid_x,img_mid_y,img_spread,"
         "lambda_A_1,lambda_A_2,lambda_A_3,lambda_A_ang_1,lambda_A_ang_2,lambda_A_ang_3";
}

namespace {

struct Writer {
  char* buf;
  std::size_t size;
  std::size_t used = 0;
  bool ok = true;

  void number(double v) noexcept {
    if (!ok) return;
    // %.17g round-trips a double; -0 printed as 0 so equal runs compare byte-equal.
    const int n = std::snprintf(buf + used, size - used, used ? ",%.17g" : "%.17g", v == 0.0 ? 0.0 : v);
    if (n < 0 || static_cast<std::size_t>(n) >= size - used) {
      ok = false;
      return;
    }
    used += static_cast<std::size_t>(n);
  }
  template <std::size_t N>
  void numbers(const std::array<double, N>& a) noexcept {
    for (const double v : a) number(v);
  }
};

}  // namespace

std::size_t formatTelemetryCsv(const TelemetryRecord& r, char* buf, std::size_t size) noexcept {
  Writer w{buf, size};
  w.number(r.t);
  w.number(r.u);
  w.numbers(r.lambda);
  w.number(r.lambda_u);
  w.numbers(r.f);
  for (const double v : {r.H, r.H_JL, r.H_S, r.H_C, r.H_traj}) w.number(v);
  w.numbers(r.q);
  w.numbers(r.qcmd);
  w.numbers(r.qc);
  w.numbers(r.y);
  w.numbers(r.tau);
  w.numbers(r.psi);
  w.numbers(r.psibar);
  w.number(r.tank);
  w.numbers(r.grip);
  w.number(static_cast<double>(r.fault));
  w.number(r.vision_age_ms);
  w.number(static_cast<double>(r.deadline_misses));
  w.number(static_cast<double>(r.missed_periods));
  w.numbers(r.img_g);
  w.numbers(r.img_o);
  w.numbers(r.img_features);
  w.numbers(r.lambda_A);
  w.numbers(r.lambda_A_ang);
  if (!w.ok || w.used + 2 > size) return 0;
  buf[w.used++] = '\n';
  buf[w.used] = '\0';
  return w.used;
}

}  // namespace isc
