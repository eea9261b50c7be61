#include "drivers/sim/cia402_sim_node.hpp"

#include <algorithm>
#include <cmath>

namespace isc::sim {

using drivers::cia402::State;
namespace cw = drivers::cia402::controlword;

Cia402SimNode::Cia402SimNode(const Cia402SimNodeParams& params) noexcept
    : params_(params),
      position_(params.initialPosition),
      pendingTarget_(params.initialPosition),
      latchedTarget_(params.initialPosition) {}

std::int32_t Cia402SimNode::position() const noexcept {
  return static_cast<std::int32_t>(std::lround(position_));
}

void Cia402SimNode::reboot() noexcept {
  state_ = State::kSwitchOnDisabled;
  nmt_ = drivers::cia402::kNmtPreOperational;
  bootUpSent_ = false;
  sinceHeartbeat_ = 0.0;
  lastControlword_ = 0;
  consumerTime_ = 0.0;  // 0x1016 back to its default: the host writes it again after a reboot
  producerSeen_ = false;
  heartbeatEventActive_ = false;
  inReaction_ = -1.0;
}

void Cia402SimNode::onFrame(const drivers::CanFrame& f, CanFrameSink& out) noexcept {
  if (f.id == drivers::cia402::kNmtId && f.dlc == 2 && (f.data[1] == 0 || f.data[1] == params_.nodeId)) {
    switch (f.data[0]) {
      case drivers::cia402::kNmtStart: nmt_ = drivers::cia402::kNmtOperational; break;
      case drivers::cia402::kNmtStop: nmt_ = drivers::cia402::kNmtStopped; break;
      case drivers::cia402::kNmtEnterPreOperational: nmt_ = drivers::cia402::kNmtPreOperational; break;
      case drivers::cia402::kNmtResetNode: reboot(); break;
      default: break;
    }
    return;
  }
  if (consumerTime_ > 0.0 && f.id == drivers::cia402::kHeartbeatBase + consumerProducer_ && f.dlc == 1) {
    producerSeen_ = true;
    sinceProducer_ = 0.0;
    heartbeatEventActive_ = false;
    return;
  }
  if (f.id == drivers::cia402::kSdoRxBase + params_.nodeId) {
    // SDO in pre-operational and operational: only the consumer heartbeat time is writable.
    if (nmt_ == drivers::cia402::kNmtStopped) return;
    drivers::cia402::SdoDownload sdo;
    if (!drivers::cia402::decodeSdoDownload(f, sdo)) {
      send(drivers::cia402::makeSdoResponse(params_.nodeId, 0, 0, false, 0x05040001u), out);  // unknown command
    } else if (sdo.index == drivers::cia402::kConsumerHeartbeatIndex && sdo.sub == 1) {
      consumerProducer_ = static_cast<std::uint8_t>((sdo.value >> 16) & 0x7F);
      consumerTime_ = static_cast<double>(sdo.value & 0xFFFF) * 1e-3;
      producerSeen_ = false;
      sinceProducer_ = 0.0;
      send(drivers::cia402::makeSdoResponse(params_.nodeId, sdo.index, sdo.sub, true), out);
    } else {
      send(drivers::cia402::makeSdoResponse(params_.nodeId, sdo.index, sdo.sub, false, 0x06020000u), out);  // no object
    }
    return;
  }
  if (nmt_ != drivers::cia402::kNmtOperational) return;  // PDOs and SYNC only in operational
  if (f.id == drivers::cia402::kRpdo1Base + params_.nodeId) {
    drivers::cia402::Rpdo1 pdo{};
    if (!drivers::cia402::decodeRpdo1(f, pdo)) return;
    applyControlword(pdo.controlword);
    pendingTarget_ = pdo.targetPosition;
  } else if (f.id == drivers::cia402::kSyncId) {
    // CSP: the target received before this SYNC becomes active now.
    latchedTarget_ = state_ == State::kOperationEnabled ? pendingTarget_ : position();
    send(drivers::cia402::makeTpdo1(params_.nodeId, {drivers::cia402::statuswordOf(state_), position()}), out);
  }
}

void Cia402SimNode::applyControlword(std::uint16_t c) noexcept {
  const bool resetEdge = (c & cw::kFaultReset) != 0 && (lastControlword_ & cw::kFaultReset) == 0;
  lastControlword_ = c;
  if (state_ == State::kFault || state_ == State::kFaultReactionActive) {
    if (resetEdge) state_ = State::kSwitchOnDisabled;
    return;
  }
  const bool disableVoltage = (c & 0x0002) == 0;
  const bool quickStop = !disableVoltage && (c & 0x0004) == 0;
  const bool shutdown = (c & 0x0087) == cw::kShutdown;
  const bool switchOn = (c & 0x008F) == cw::kSwitchOn;
  const bool enableOp = (c & 0x008F) == cw::kEnableOperation;
  const State before = state_;
  transition(disableVoltage, quickStop, shutdown, switchOn, enableOp);
  // No operation while the master's heartbeat is missing: it must be heard again first.
  if (heartbeatEventActive_ && state_ == State::kOperationEnabled && before != State::kOperationEnabled) state_ = before;
}

void Cia402SimNode::transition(bool disableVoltage, bool quickStop, bool shutdown, bool switchOn,
                               bool enableOp) noexcept {
  switch (state_) {
    case State::kNotReadyToSwitchOn: break;
    case State::kSwitchOnDisabled:
      if (shutdown) state_ = State::kReadyToSwitchOn;
      break;
    case State::kReadyToSwitchOn:
      if (switchOn)
        state_ = State::kSwitchedOn;
      else if (disableVoltage || quickStop)
        state_ = State::kSwitchOnDisabled;
      break;
    case State::kSwitchedOn:
      if (enableOp)
        state_ = State::kOperationEnabled;
      else if (shutdown)
        state_ = State::kReadyToSwitchOn;
      else if (disableVoltage || quickStop)
        state_ = State::kSwitchOnDisabled;
      break;
    case State::kOperationEnabled:
      if (quickStop)
        state_ = State::kQuickStopActive;
      else if (disableVoltage)
        state_ = State::kSwitchOnDisabled;
      else if (shutdown)
        state_ = State::kReadyToSwitchOn;
      else if (switchOn)
        state_ = State::kSwitchedOn;
      break;
    case State::kQuickStopActive:
      if (disableVoltage)
        state_ = State::kSwitchOnDisabled;
      else if (enableOp)
        state_ = State::kOperationEnabled;
      break;
    case State::kFaultReactionActive:
    case State::kFault: break;
  }
}

void Cia402SimNode::advance(double dt, CanFrameSink& out) noexcept {
  if (!bootUpSent_) {
    send(drivers::cia402::makeHeartbeat(params_.nodeId, drivers::cia402::kNmtBootUp), out);
    bootUpSent_ = true;
  }
  sinceHeartbeat_ += dt;
  if (sinceHeartbeat_ >= params_.heartbeatPeriod) {
    sinceHeartbeat_ = 0.0;
    send(drivers::cia402::makeHeartbeat(params_.nodeId, nmt_), out);
  }
  if (consumerTime_ > 0.0 && producerSeen_) {
    sinceProducer_ += dt;
    if (sinceProducer_ > consumerTime_ && !heartbeatEventActive_) {
      heartbeatEventActive_ = true;
      ++heartbeatEvents_;
      send(drivers::cia402::makeEmcy(params_.nodeId, {drivers::cia402::kEmcyHeartbeatError, 0x11}), out);
      if (state_ == State::kOperationEnabled) {
        state_ = State::kQuickStopActive;
        latchedTarget_ = position();
        inReaction_ = 0.0;
      } else if (state_ != State::kFault && state_ != State::kFaultReactionActive) {
        state_ = State::kSwitchOnDisabled;
      }
    }
  }
  if (inReaction_ >= 0.0) {
    inReaction_ += dt;
    if (state_ != State::kQuickStopActive) {
      inReaction_ = -1.0;
    } else if (inReaction_ >= params_.quickStopTime) {
      state_ = State::kSwitchOnDisabled;  // the quick stop ramp is over: power off
      inReaction_ = -1.0;
    }
  }
  if (state_ == State::kOperationEnabled) {
    const double v =
        std::clamp((latchedTarget_ - position_) / params_.timeConstant, -params_.maxVelocity, params_.maxVelocity);
    position_ += v * dt;
  }
}

void Cia402SimNode::injectFault(std::uint16_t errorCode, CanFrameSink& out) noexcept {
  state_ = State::kFault;
  send(drivers::cia402::makeEmcy(params_.nodeId, {errorCode, 0x01}), out);
}

}  // namespace isc::sim
