#include "drivers/sim/virtuose_device_simulator.hpp"

#include <algorithm>
#include <array>

namespace isc::sim {

namespace w = drivers::virtuose::wire;

VirtuoseDeviceSimulator::VirtuoseDeviceSimulator(const drivers::UdpLinkConfig& config, const hal::Clock& clock,
                                                 double period, std::uint64_t seed)
    : link_(config, clock, w::kCommandFrame, w::kStateFrame, &w::decodeCommand, &w::classifyCommand),
      clock_(clock),
      period_(period),
      downLine_(seed),
      upLine_(seed ^ 0x9E3779B97F4A7C15ull),  // the two directions draw independently
      maxDatagramsPerPoll_(config.maxDatagramsPerTick) {}

bool VirtuoseDeviceSimulator::publish(const hal::HapticVector& position, const hal::HapticVector& velocity,
                                      hal::HapticButtons buttons, bool fault) noexcept {
  w::StatePayload s{};
  for (int i = 0; i < hal::kHapticDofs; ++i) {
    s.position[i] = position[i];
    s.velocity[i] = velocity[i];
  }
  s.buttons = (buttons.deadman ? w::kButtonDeadman : 0u) | (buttons.estop ? w::kButtonEstop : 0u);
  s.deviceStatus = fault ? w::kDeviceFault : w::kDeviceOk;
  std::array<std::uint8_t, sizeof(w::StatePayload)> bytes{};
  w::encodeState(s, bytes.data());
  if (!up_.active() && upLine_.inFlight() == 0) return link_.send(bytes.data());
  // Framed now (sequence, timestamp, echo and hold as of now), delivered later: the PC's round
  // trip then includes the up-link's delay, as on a real network.
  const double now = clock_.now();
  const std::size_t size = link_.encode(bytes.data(), scratch_.data());
  upLine_.push(scratch_.data(), size, true, now, up_);
  releaseStates(now);
  return true;
}

void VirtuoseDeviceSimulator::releaseStates(double now) noexcept {
  DatagramDelayLine::Datagram d;
  while (upLine_.pop(now, d)) (void)link_.sendEncoded(d.data, d.size);
}

bool VirtuoseDeviceSimulator::poll() noexcept {
  if (!down_.active() && downLine_.inFlight() == 0) return link_.poll();
  const double now = clock_.now();
  int taken = 0;
  for (; taken < maxDatagramsPerPoll_; ++taken) {
    std::size_t size = 0;
    bool fromPeer = false;
    if (link_.take(scratch_.data(), size, fromPeer) != drivers::UdpSocket::Receive::kDatagram) break;
    downLine_.push(scratch_.data(), std::min(size, scratch_.size()), fromPeer, now, down_);
  }
  int fresh = 0;
  DatagramDelayLine::Datagram d;
  while (downLine_.pop(now, d)) {
    if (link_.offer(d.data, d.size, d.fromPeer, now)) ++fresh;
  }
  link_.settle(fresh, taken >= maxDatagramsPerPoll_, now);
  releaseStates(now);
  return fresh > 0;
}

hal::HapticVector VirtuoseDeviceSimulator::appliedForce() const noexcept {
  hal::HapticVector f = hal::HapticVector::Zero();
  if (!link_.linkUp()) return f;
  const w::CommandPayload& c = link_.latest();
  if (c.mode == w::kModeCoupling) return tau_;
  if ((c.flags & w::kFlagForcesEnabled) == 0) return f;
  for (int i = 0; i < hal::kHapticDofs; ++i) f[i] = c.force[i];
  return f;
}

bool VirtuoseDeviceSimulator::adopt(const w::CommandPayload& c, const MasterVector& y) noexcept {
  MasterCouplingParameters mc;
  PspmParameters pp;
  for (int i = 0; i < kMasterDofs; ++i) {
    mc.K_M[i] = c.stiffness[i];
    mc.B_M[i] = c.damping[i];
    mc.tau_max[i] = c.maxForce[i];
  }
  pp.E_max = c.maxEnergy;
  if (coupling_) {
    if (coupling_->active()) return true;  // the spring is connected: new gains wait for a disconnection
    const MasterCouplingParameters& law = coupling_->law().parameters();
    if (law.K_M == mc.K_M && law.B_M == mc.B_M && coupling_->pspm().parameters().E_max == pp.E_max &&
        law.tau_max == mc.tau_max) {
      return true;
    }
    // E(0) is the device's, once: a firmware that sends another one (restarted, reconfigured)
    // must not refill the reservoir, or the bound W ≤ E(0) + Z would not hold across it.
    pp.E_0 = std::min(coupling_->reservoir(), pp.E_max);
  } else {
    pp.E_0 = c.initialEnergy;
  }
  try {
    coupling_.emplace(mc, period_, pp);  // validated ranges on the wire: this does not throw
  } catch (...) {
    coupling_.reset();
    return false;
  }
  coupling_->reset(y);
  ++adoptions_;
  return true;
}

const hal::HapticVector& VirtuoseDeviceSimulator::render(const hal::HapticVector& y_k, bool deadman) noexcept {
  const bool fresh = link_.linkUp();
  const w::CommandPayload& c = link_.latest();
  sample_.commandFresh = fresh;
  sample_.coupling = link_.everAccepted() && c.mode == w::kModeCoupling;
  if (sample_.coupling && adopt(c, y_k)) {
    MasterVector psi;
    for (int i = 0; i < kMasterDofs; ++i) psi[i] = c.setPoint[i];
    const bool enabled = DeviceCoupling::enabledAtDevice(fresh, (c.flags & w::kFlagForcesEnabled) != 0, deadman);
    tau_ = coupling_->step(y_k, psi, enabled);
    sample_.psiBar = coupling_->psiBar();
    sample_.reservoir = coupling_->reservoir();
  } else {
    // Force mode (or no command yet): a coupling rendered before is disconnected, following
    // the handle, so a return to coupling mode reconnects at ψ̄ = y.
    if (coupling_) (void)coupling_->step(y_k, y_k, false);
    tau_ = appliedForce();
    sample_.psiBar.setZero();
    sample_.reservoir = coupling_ ? coupling_->reservoir() : 0.0;
  }
  sample_.tau = tau_;
  return tau_;
}

}  // namespace isc::sim
