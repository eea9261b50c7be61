#pragma once
// A simulated CiA 402 drive node in cyclic synchronous position mode: NMT, the power
// state machine driven by the controlword, SYNC-triggered TPDO1, heartbeat producer,
// EMCY on an injected fault, position following the target with a first-order lag, and the
// heartbeat consumer (object 0x1016:01, written by the host over SDO at start-up): once
// the producer's first heartbeat came, a gap longer than the consumer time is a heartbeat
// event — EMCY 0x8130, quick stop, then switch-on disabled after quickStopTime (CiA 402
// abort connection option "quick stop"), as a drive whose master died must stop.
#include <cstdint>

#include "drivers/can/cia402.hpp"

namespace isc::sim {

/// Where a node puts the frames it produces (the in-process bus).
class CanFrameSink {
 public:
  virtual ~CanFrameSink() = default;
  virtual void deliver(const drivers::CanFrame& frame) noexcept = 0;
};

struct Cia402SimNodeParams {
  std::uint8_t nodeId = 1;           ///< 1..127
  double timeConstant = 0.01;        ///< position lag (s), > 0
  double maxVelocity = 1.0e6;        ///< |velocity| bound (counts/s)
  double heartbeatPeriod = 0.01;     ///< heartbeat producer time (s)
  std::int32_t initialPosition = 0;  ///< counts
  double quickStopTime = 0.05;       ///< s in quick stop active after a heartbeat event, then switch-on disabled
};

class Cia402SimNode {
 public:
  explicit Cia402SimNode(const Cia402SimNodeParams& params = {}) noexcept;

  /// A frame on the bus (the node sees every frame, like a real bus).
  void onFrame(const drivers::CanFrame& frame, CanFrameSink& out) noexcept;
  /// Advances time by dt (s): motion, heartbeat, boot-up message.
  void advance(double dt, CanFrameSink& out) noexcept;

  /// Drive fault with a CiA 402 error code (e.g. 0x2310 over-current): EMCY is sent, state -> fault.
  void injectFault(std::uint16_t errorCode, CanFrameSink& out) noexcept;
  /// A silent node sends nothing (cable pulled); it still receives.
  void setSilent(bool silent) noexcept { silent_ = silent; }
  /// Power cycle: back to boot-up, pre-operational, switch-on disabled.
  void reboot() noexcept;

  std::uint8_t nodeId() const noexcept { return params_.nodeId; }
  drivers::cia402::State state() const noexcept { return state_; }
  drivers::cia402::NmtState nmtState() const noexcept { return nmt_; }
  std::int32_t position() const noexcept;
  std::int32_t latchedTarget() const noexcept { return latchedTarget_; }
  /// The consumer heartbeat time the host configured (s, 0: off) and its producer.
  double consumerTime() const noexcept { return consumerTime_; }
  std::uint8_t consumerProducer() const noexcept { return consumerProducer_; }
  /// Heartbeat events so far (the producer fell silent for longer than the consumer time).
  unsigned heartbeatEvents() const noexcept { return heartbeatEvents_; }

 private:
  void applyControlword(std::uint16_t cw) noexcept;
  void transition(bool disableVoltage, bool quickStop, bool shutdown, bool switchOn, bool enableOp) noexcept;
  void send(const drivers::CanFrame& f, CanFrameSink& out) const noexcept {
    if (!silent_) out.deliver(f);
  }

  Cia402SimNodeParams params_;
  drivers::cia402::State state_ = drivers::cia402::State::kSwitchOnDisabled;
  drivers::cia402::NmtState nmt_ = drivers::cia402::kNmtPreOperational;
  double position_ = 0.0;  // counts, kept fractional so slow motion is not lost to rounding
  std::int32_t pendingTarget_ = 0;
  std::int32_t latchedTarget_ = 0;
  std::uint16_t lastControlword_ = 0;
  double sinceHeartbeat_ = 0.0;
  bool bootUpSent_ = false;
  bool silent_ = false;
  double consumerTime_ = 0.0;
  std::uint8_t consumerProducer_ = 0;
  bool producerSeen_ = false;
  double sinceProducer_ = 0.0;
  bool heartbeatEventActive_ = false;
  double inReaction_ = -1.0;  // s in the heartbeat event's quick stop, < 0: none
  unsigned heartbeatEvents_ = 0;
};

}  // namespace isc::sim
