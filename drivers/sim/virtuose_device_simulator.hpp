#pragma once
// The device end of the Virtuose UDP link, bundled so the firmware and the tests run
// without the Haption hardware. It publishes the handle state the caller sets and
// applies the same validation to the commands it receives. The two DOFs the firmware
// does not use are not modelled (the real device side holds them with a spring).
//
// Both command modes of the wire (docs/protocols.md): force mode applies the force as sent;
// coupling mode renders eq. (17) with PSPM on the device's own samples, every device period
// (render()), from the newest set-point received: the same DeviceCoupling as the simulated
// cell's device end, with the same switch (DeviceCoupling::enabledAtDevice). For the bench
// it can stand a simulated network between its socket and its link (setWire()).
#include <array>
#include <optional>

#include "control/haptics/device_coupling.hpp"
#include "drivers/common/datagram_link.hpp"
#include "drivers/sim/datagram_delay_line.hpp"
#include "drivers/virtuose/virtuose_wire.hpp"
#include "hal/haptic_device.hpp"

namespace isc::sim {

class VirtuoseDeviceSimulator {
 public:
  /// config.peerPort is the PC driver's port; period is the device's own sampling period
  /// (PSPM's T, s); seed the wire's loss and jitter draws. Throws on socket failure.
  VirtuoseDeviceSimulator(const drivers::UdpLinkConfig& config, const hal::Clock& clock, double period = 0.001,
                          std::uint64_t seed = 1);

  /// Sends one state datagram (position m/rad, velocity m/s/rad/s, buttons, fault), through
  /// the up-link's delay line when one is set.
  bool publish(const hal::HapticVector& position, const hal::HapticVector& velocity, hal::HapticButtons buttons,
               bool fault) noexcept;
  /// The state datagram of this period lost on the wire (its sequence number used, nothing sent).
  void losePublish() noexcept { link_.skipSequence(); }
  /// Drains received commands (through the down-link's delay line when one is set, releasing
  /// what has arrived, and sending what the up-link releases); true if a new one was accepted.
  bool poll() noexcept;
  /// Last accepted force (N, Nm), zero when the command was not flagged enabled (force mode;
  /// in coupling mode: what the last render() applied).
  hal::HapticVector appliedForce() const noexcept;
  bool commandLinkUp() const noexcept { return link_.linkUp(); }

  /// One device period at the handle's sample y_k (m, rad), with the device's own deadman:
  /// the force to apply over the period (N, N·m). Coupling mode: DeviceCoupling's τ_k towards
  /// the newest set-point, zero while the command is not fresh (the link timeout), forces are
  /// not enabled or the deadman is released. Force mode: the last accepted force, as
  /// appliedForce() (the firmware's τ; the firmware checks the deadman).
  const hal::HapticVector& render(const hal::HapticVector& y_k, bool deadman) noexcept;

  /// The device's view of its port after the last render().
  struct Sample {
    MasterVector tau = MasterVector::Zero();
    MasterVector psiBar = MasterVector::Zero();  ///< coupling mode; else 0
    double reservoir = 0.0;                      ///< coupling mode: PSPM's E (J); else 0
    bool commandFresh = false;
    bool coupling = false;                       ///< the newest command was coupling mode
  };
  const Sample& sample() const noexcept { return sample_; }
  /// The coupling the device renders (after the first coupling command), for tests and records.
  const DeviceCoupling* coupling() const noexcept { return coupling_ ? &*coupling_ : nullptr; }
  /// Parameter sets adopted from the wire (1 after the first coupling command; more when the
  /// firmware's changed while the spring was disconnected).
  std::uint64_t parameterAdoptions() const noexcept { return adoptions_; }

  /// The wire's condition from now on, each way (down: commands, up: states).
  void setWire(const WireCondition& down, const WireCondition& up) noexcept {
    down_ = down;
    up_ = up;
  }
  const DatagramDelayLine& downLine() const noexcept { return downLine_; }
  const DatagramDelayLine& upLine() const noexcept { return upLine_; }

  const drivers::LinkCounters& counters() const noexcept { return link_.counters(); }
  /// The round trip the device end measures from the PC's echo of its states (the largest of
  /// the last 64, s; < 0 before the first): both wire delays and the PC's hold.
  double roundTrip() const noexcept { return link_.roundTrip(); }
  /// Commands refused for a bad value, by reason (virtuose::wire::CommandReject).
  std::uint64_t rejected(drivers::virtuose::wire::CommandReject r) const noexcept {
    return link_.counters().badValueByReason[static_cast<std::size_t>(r)];
  }
  std::uint32_t session() const noexcept { return link_.session(); }
  std::uint16_t localPort() const noexcept { return link_.localPort(); }

 private:
  bool adopt(const drivers::virtuose::wire::CommandPayload& c, const MasterVector& y) noexcept;
  void releaseStates(double now) noexcept;

  drivers::DatagramLink<drivers::virtuose::wire::CommandPayload> link_;
  const hal::Clock& clock_;
  double period_;
  std::optional<DeviceCoupling> coupling_;
  std::uint64_t adoptions_ = 0;
  Sample sample_;
  hal::HapticVector tau_ = hal::HapticVector::Zero();
  WireCondition down_;
  WireCondition up_;
  DatagramDelayLine downLine_;
  DatagramDelayLine upLine_;
  std::array<std::uint8_t, drivers::datagram::kMaxDatagramSize> scratch_{};
  int maxDatagramsPerPoll_;
};

}  // namespace isc::sim
