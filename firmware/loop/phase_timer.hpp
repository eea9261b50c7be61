#pragma once
// Per-phase compute time of one tick, for the timing audit and the tick statistics.
// mark(p) closes phase p at the current time; the clock is CLOCK_MONOTONIC read through
// the vDSO (no system call), or a simulated one in tests.
#include <array>
#include <cstdint>

namespace isc {

enum class TickPhase : std::uint8_t {
  kHalRead = 0,
  kInputChecks,
  kEstimation,
  kOperatorCommand,
  kTrajectoryEdit,
  kCorrector,
  kCuesPspm,
  kCameraArm,
  kGripperArm,
  kOutputChecks,
  kHalWrite,
  kTelemetry,
  kCount
};

inline constexpr int kTickPhases = static_cast<int>(TickPhase::kCount);

/// Names as the audit prints them (and its JSON keys).
const char* phaseName(TickPhase phase) noexcept;

class PhaseTimer {
 public:
  using Clock = std::int64_t (*)() noexcept;  ///< ns
  explicit PhaseTimer(Clock clock = nullptr) noexcept : clock_(clock) {}

  void begin() noexcept {
    durations_.fill(0);
    last_ = now();
    start_ = last_;
  }
  void mark(TickPhase phase) noexcept {
    const std::int64_t t = now();
    durations_[static_cast<std::size_t>(phase)] += t - last_;
    last_ = t;
  }
  std::int64_t total() const noexcept { return last_ - start_; }
  std::int64_t duration(TickPhase phase) const noexcept { return durations_[static_cast<std::size_t>(phase)]; }
  const std::array<std::int64_t, kTickPhases>& durations() const noexcept { return durations_; }
  bool enabled() const noexcept { return clock_ != nullptr; }

 private:
  std::int64_t now() const noexcept { return clock_ ? clock_() : 0; }
  Clock clock_;
  std::int64_t start_ = 0;
  std::int64_t last_ = 0;
  std::array<std::int64_t, kTickPhases> durations_{};
};

/// CLOCK_MONOTONIC in ns.
std::int64_t monotonicNanoseconds() noexcept;

}  // namespace isc
