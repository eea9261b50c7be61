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
  state_ = State::switchOnDisabled;
  nmt_ = drivers::cia402::kNmtPreOperational;
  bootUpSent_ = false;
  sinceHeartbeat_ = 0.0;
  lastControlword_ = 0;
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
  if (nmt_ != drivers::cia402::kNmtOperational) return;  // PDOs and SYNC only in operational
  if (f.id == drivers::cia402::kRpdo1Base + params_.nodeId) {
    drivers::cia402::Rpdo1 pdo{};
    if (!drivers::cia402::decodeRpdo1(f, pdo)) return;
    applyControlword(pdo.controlword);
    pendingTarget_ = pdo.targetPosition;
  } else if (f.id == drivers::cia402::kSyncId) {
    // CSP: the target received before this SYNC becomes active now.
    latchedTarget_ = state_ == State::operationEnabled ? pendingTarget_ : position();
    send(drivers::cia402::makeTpdo1(params_.nodeId, {drivers::cia402::statuswordOf(state_), position()}), out);
  }
}

void Cia402SimNode::applyControlword(std::uint16_t c) noexcept {
  const bool resetEdge = (c & cw::kFaultReset) != 0 && (lastControlword_ & cw::kFaultReset) == 0;
  lastControlword_ = c;
  if (state_ == State::fault || state_ == State::faultReactionActive) {
    if (resetEdge) state_ = State::switchOnDisabled;
    return;
  }
  const bool disableVoltage = (c & 0x0002) == 0;
  const bool quickStop = !disableVoltage && (c & 0x0004) == 0;
  const bool shutdown = (c & 0x0087) == cw::kShutdown;
  const bool switchOn = (c & 0x008F) == cw::kSwitchOn;
  const bool enableOp = (c & 0x008F) == cw::kEnableOperation;
  switch (state_) {
    case State::notReadyToSwitchOn: break;
    case State::switchOnDisabled:
      if (shutdown) state_ = State::readyToSwitchOn;
      break;
    case State::readyToSwitchOn:
      if (switchOn)
        state_ = State::switchedOn;
      else if (disableVoltage || quickStop)
        state_ = State::switchOnDisabled;
      break;
    case State::switchedOn:
      if (enableOp)
        state_ = State::operationEnabled;
      else if (shutdown)
        state_ = State::readyToSwitchOn;
      else if (disableVoltage || quickStop)
        state_ = State::switchOnDisabled;
      break;
    case State::operationEnabled:
      if (quickStop)
        state_ = State::quickStopActive;
      else if (disableVoltage)
        state_ = State::switchOnDisabled;
      else if (shutdown)
        state_ = State::readyToSwitchOn;
      else if (switchOn)
        state_ = State::switchedOn;
      break;
    case State::quickStopActive:
      if (disableVoltage)
        state_ = State::switchOnDisabled;
      else if (enableOp)
        state_ = State::operationEnabled;
      break;
    case State::faultReactionActive:
    case State::fault: break;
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
  if (state_ == State::operationEnabled) {
    const double v =
        std::clamp((latchedTarget_ - position_) / params_.timeConstant, -params_.maxVelocity, params_.maxVelocity);
    position_ += v * dt;
  }
}

void Cia402SimNode::injectFault(std::uint16_t errorCode, CanFrameSink& out) noexcept {
  state_ = State::fault;
  send(drivers::cia402::makeEmcy(params_.nodeId, {errorCode, 0x01}), out);
}

}  // namespace isc::sim
