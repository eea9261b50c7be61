// The simulated cell's haptic link (drivers/sim/sim_cell): both directions delayed, datagrams
// lost and late, the round trip as the PC's driver measures it, and the coupling rendered at
// the device end (docs/simulation.md, docs/haptics.md).
#include "drivers/sim/sim_cell.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "tests/support/alloc_counter.hpp"
#include "tests/support/test_data.hpp"

namespace isc::sim {
namespace {

constexpr double kT = 1e-3;

SimCellParameters cellParameters(bool couplingAtDevice) {
  SimCellParameters p;
  p.gripperArm = test::viper850();
  p.cameraArm = test::viper850();
  p.couplingAtDevice = couplingAtDevice;
  p.period = kT;
  p.pspm.E_0 = 0.05;
  return p;
}

/// The PC's side of one period: read the state the link delivered, send a command.
struct Pc {
  SimCell& cell;
  hal::HapticState read() { return cell.devices().haptic.read(); }
  void send(const MasterVector& setPoint, bool enabled = true, const MasterVector& force = MasterVector::Zero()) {
    hal::HapticCommand c;
    c.force = force;
    c.setPoint = setPoint;
    c.forcesEnabled = enabled;
    EXPECT_EQ(cell.devices().haptic.write(c), hal::HapticWriteResult::kOk);
  }
};

TEST(SimCellHapticLink, TheRoundTripIsBothDelaysPlusTheDevicesPeriod) {
  const RestingHand hand;
  SimCell cell(cellParameters(true), hand);
  Pc pc{cell};
  SimFaults f;
  f.hapticDelayUp = 0.030;
  f.hapticDelayDown = 0.020;
  for (int k = 0; k < 300; ++k) {
    pc.send(MasterVector::Zero());
    cell.advance(f);
  }
  EXPECT_NEAR(cell.measuredRoundTrip(), 0.051, 1e-9);
  EXPECT_NEAR(pc.read().roundTripDelay, 0.051, 1e-9);
  EXPECT_EQ(pc.read().status, hal::HapticLinkStatus::kOk);
  // The state that arrives is the one sent 30 ms ago: its sequence is 30 behind.
  EXPECT_EQ(pc.read().sequence, 300u - 30u);
}

TEST(SimCellHapticLink, ADelayThatRisesIsASilenceAndTheLinkIsLostAfterTheTimeout) {
  const RestingHand hand;
  SimCell cell(cellParameters(true), hand);
  Pc pc{cell};
  SimFaults f;
  for (int k = 0; k < 100; ++k) {
    pc.send(MasterVector::Zero());
    cell.advance(f);
  }
  f.hapticDelayUp = f.hapticDelayDown = 0.100;
  std::vector<hal::HapticLinkStatus> status;
  for (int k = 0; k < 200; ++k) {
    pc.send(MasterVector::Zero());
    cell.advance(f);
    status.push_back(pc.read().status);
  }
  EXPECT_EQ(status[40], hal::HapticLinkStatus::kOk);        // 41 ms of silence
  EXPECT_EQ(status[60], hal::HapticLinkStatus::kLinkLost);  // 61 ms > the 50 ms timeout
  EXPECT_EQ(status[150], hal::HapticLinkStatus::kOk);       // the delayed states arrive
  EXPECT_NEAR(cell.measuredRoundTrip(), 0.201, 1e-9);
}

TEST(SimCellHapticLink, LossDropsTheFractionAskedTheSameSeedGivesTheSameRunAndStatesNeverGoBack) {
  auto run = [](std::uint64_t seed, std::vector<std::uint64_t>& seen) {
    const RestingHand hand;
    SimCell cell(cellParameters(true), hand);
    Pc pc{cell};
    SimFaults f;
    f.hapticLoss = 0.5;
    f.hapticJitter = 0.010;
    f.hapticDelayUp = f.hapticDelayDown = 0.005;
    f.hapticLinkSeed = seed;
    for (int k = 0; k < 20000; ++k) {
      pc.send(MasterVector::Zero());
      cell.advance(f);
      seen.push_back(pc.read().sequence);
    }
    return std::array<double, 2>{static_cast<double>(cell.commandsDropped()) / 20000.0,
                                 static_cast<double>(cell.statesDropped()) / 20000.0};
  };
  std::vector<std::uint64_t> a, b, c;
  const auto dropped = run(7, a);
  run(7, b);
  run(8, c);
  EXPECT_NEAR(dropped[0], 0.5, 0.02);
  EXPECT_NEAR(dropped[1], 0.5, 0.02);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (std::size_t k = 1; k < a.size(); ++k) ASSERT_GE(a[k], a[k - 1]) << "an older state was delivered after a newer one";
}

TEST(SimCellHapticLink, TheDeviceRendersTheCouplingFromTheSetPointAndStopsOnItsOwn) {
  const RestingHand hand;
  SimCell cell(cellParameters(true), hand);
  Pc pc{cell};
  const MasterVector psi = (MasterVector() << 0.01, 0.0, 0.0, 0.0).finished();
  pc.send(psi, true, MasterVector::Constant(9.0));  // the force field is not what a coupling device applies
  cell.advance({});
  // φ = ½ 150 0.01² = 7.5 mJ is within E(0) = 50 mJ: ψ̄ = ψ, τ = K_M (ψ − y) at y = 0.
  EXPECT_NEAR(cell.deviceSample().tau[0], 1.5, 1e-12);
  for (int i = 1; i < kMasterDofs; ++i) EXPECT_EQ(cell.deviceSample().tau[i], 0.0) << i;
  EXPECT_NEAR(cell.deviceSample().reservoir, 0.05 - 0.0075, 1e-12);
  pc.send(psi, false);
  cell.advance({});
  EXPECT_EQ(cell.deviceSample().tau, MasterVector::Zero()) << "forces disabled by the firmware";
  // Nothing received for longer than the link timeout: the device's own watchdog.
  SimFaults cut;
  cut.hapticLoss = 1.0;
  for (int k = 0; k < 60; ++k) {
    pc.send(psi, true);
    cell.advance(cut);
  }
  EXPECT_FALSE(cell.deviceSample().commandFresh);
  EXPECT_EQ(cell.deviceSample().tau, MasterVector::Zero());
}

TEST(SimCellHapticLink, WithForcesSentTheDeviceAppliesThemAsTheyArrive) {
  const RestingHand hand;
  SimCell cell(cellParameters(false), hand);
  Pc pc{cell};
  SimFaults f;
  f.hapticDelayDown = 0.003;
  const MasterVector force = MasterVector::Constant(0.5);
  std::vector<double> applied;
  for (int k = 0; k < 6; ++k) {
    pc.send(MasterVector::Zero(), true, k == 0 ? force : MasterVector::Zero());
    cell.advance(f);
    applied.push_back(cell.deviceSample().tau[0]);
  }
  EXPECT_EQ(applied, (std::vector<double>{0.0, 0.0, 0.0, 0.5, 0.0, 0.0}));
}

TEST(SimCellHapticLink, AdvanceDoesNotAllocate) {
  const RestingHand hand;
  SimCell cell(cellParameters(true), hand);
  Pc pc{cell};
  SimFaults f;
  f.hapticLoss = 0.3;
  f.hapticJitter = 0.004;
  f.hapticDelayUp = 0.05;
  const test::NoAllocGuard guard;
  for (int k = 0; k < 500; ++k) {
    pc.send(MasterVector::Constant(0.001));
    cell.advance(f);
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace isc::sim
