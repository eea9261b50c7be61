#pragma once
// hal::HapticDevice through Haption's closed VirtuoseAPI (seam; built only with
// -DISC_WITH_VIRTUOSE_API=ON when virtuoseAPI.h and its library are found).
//
// The API runs its own communication loop (virtStartLoop); read()/write() exchange
// values with that loop's cache. The firmware's 4 DOFs are taken from the 6-DOF handle
// pose (translation, rotation about the device base z axis); the rotations about x
// and y are held here at their start-up value by a software spring-damper
// (holdStiffness, holdDamping) added to the torque sent to the device.
//
// With the coupling at the device ([haptics] coupling = "device", docs/haptics.md) this backend
// is the device end: the API's loop and this process share the PC, the handle's position is
// sampled in read() at the tick's rate (the API's time step), and write() renders eq. (17) with
// PSPM on that sample (DeviceCoupling, the simulated cell's and the gateway's), towards the
// command's set-point. There is no link between the sample and the force, hence nothing for a
// delay to break; the switch is the device's own deadman and the command's "forces enabled".
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "control/haptics/device_coupling.hpp"
#include "hal/clock.hpp"
#include "hal/haptic_device.hpp"

namespace isc::drivers {

struct VirtuoseApiConfig {
  std::string address = "127.0.0.1#5000";  ///< the controller, in VirtuoseAPI's "host#port" form
  double timeStep = 0.001;                 ///< API loop period (s)
  double holdStiffness = 2.0;              ///< held rotations (Nm/rad)
  double holdDamping = 0.05;               ///< held rotations (Nm s/rad)
  double maxForce = 15.0;                  ///< N
  double maxTorque = 1.0;                  ///< Nm
  /// Render the coupling here (the set-point's spring with PSPM), not the command's force.
  bool couplingAtDevice = false;
  MasterCouplingParameters coupling;  ///< couplingAtDevice: K_M, B_M, τ_max of eq. (17)
  PspmParameters pspm;                ///< couplingAtDevice: the reservoir (K_M, B_M the coupling's, T = timeStep)
};

class VirtuoseApiDevice final : public hal::HapticDevice {
 public:
  /// Opens the device, selects impedance control and powers it; throws
  /// std::runtime_error with the API's error message (start-up only).
  VirtuoseApiDevice(const VirtuoseApiConfig& config, const hal::Clock& clock);
  ~VirtuoseApiDevice() override;
  VirtuoseApiDevice(const VirtuoseApiDevice&) = delete;
  VirtuoseApiDevice& operator=(const VirtuoseApiDevice&) = delete;

  hal::HapticState read() noexcept override;
  hal::HapticWriteResult write(const hal::HapticCommand& command) noexcept override;

 private:
  VirtuoseApiConfig config_;
  const hal::Clock& clock_;
  void* context_ = nullptr;             // VirtContext
  std::array<double, 3> heldAngles_{};  // rotation vector x, y, z of the handle (rad) at the last read
  std::array<double, 3> heldRates_{};   // rad/s
  std::uint64_t reads_ = 0;
  std::optional<DeviceCoupling> deviceCoupling_;  // couplingAtDevice: built at start-up
  std::array<double, 4> sampled_{};               // y_k of the last successful read() (m, rad)
  bool sampleValid_ = false;
  bool resynchronise_ = true;  // no sample yet, or the last read failed: the next one restarts the damper
  bool deadman_ = false;
};

}  // namespace isc::drivers
