// The VirtuoseAPI backend (drivers/virtuose/virtuose_api_device.cpp) against a scripted
// stand-in of Haption's API (fake_api/): the start-up sequence, the handle's state mapped to
// the HAL's four DOFs, the wrench it sends (clamped, the two unused rotations held), the
// coupling rendered on its own samples, and every failing call an error or a lost link —
// compiled and run on every build, although the SDK is not here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "drivers/sim/simulated_clock.hpp"
#include "drivers/virtuose/virtuose_api_device.hpp"
#include "tests/drivers/virtuose/fake_api/fake_virtuose.hpp"
#include "tests/drivers/virtuose/fake_api/virtuoseAPI.h"

namespace isc::drivers {
namespace {

namespace fake = isc::test::fake_virtuose;

class VirtuoseApiDeviceTest : public ::testing::Test {
 protected:
  void SetUp() override { fake::reset(); }
  sim::SimulatedClock clock_;
};

TEST_F(VirtuoseApiDeviceTest, OpensInImpedanceModePowersOnAndStartsItsLoopThenPowersOffAndCloses) {
  VirtuoseApiConfig config;
  config.address = "192.0.2.7#5000";
  config.timeStep = 0.001;
  {
    VirtuoseApiDevice device(config, clock_);
    EXPECT_EQ(fake::device().openedAddress, "192.0.2.7#5000");
    EXPECT_EQ(fake::device().commandType, COMMAND_TYPE_IMPEDANCE);
    EXPECT_FLOAT_EQ(fake::device().timeStep, 0.001f);
    EXPECT_EQ(fake::device().power, 1);
    EXPECT_TRUE(fake::device().looping);
    // The loop starts last, once everything it runs with is set.
    EXPECT_EQ(fake::device().calls.back(), "virtStartLoop");
  }
  EXPECT_FALSE(fake::device().looping);
  EXPECT_EQ(fake::device().power, 0);
  EXPECT_FALSE(fake::device().open);
}

TEST_F(VirtuoseApiDeviceTest, AControllerThatCannotBeOpenedOrRefusesACallIsAStartUpErrorWithTheApisMessage) {
  fake::device().refuseOpen = true;
  try {
    VirtuoseApiDevice device(VirtuoseApiConfig{}, clock_);
    FAIL() << "opened a device the API refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("virtOpen"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no controller"), std::string::npos) << e.what();
  }
  fake::reset();
  fake::device().failingCall = "virtSetCommandType";
  EXPECT_THROW(VirtuoseApiDevice(VirtuoseApiConfig{}, clock_), std::runtime_error);
  EXPECT_EQ(fake::device().power, 0) << "powered although the command type was refused";
}

TEST_F(VirtuoseApiDeviceTest, ReadsTheHandleAsThreeTranslationsAndTheRollWithItsButtons) {
  VirtuoseApiDevice device(VirtuoseApiConfig{}, clock_);
  const double roll = 0.3;  // about z: q = (0, 0, sin(roll/2), cos(roll/2))
  fake::device().pose = {0.01f, -0.02f, 0.03f, 0.0f, 0.0f, static_cast<float>(std::sin(roll / 2)),
                         static_cast<float>(std::cos(roll / 2))};
  fake::device().speed = {0.1f, 0.2f, -0.3f, 0.0f, 0.0f, 0.5f};
  fake::device().deadman = 1;
  const hal::HapticState s = device.read();
  EXPECT_EQ(s.status, hal::HapticLinkStatus::kOk);
  EXPECT_NEAR(s.position[0], 0.01, 1e-7);
  EXPECT_NEAR(s.position[1], -0.02, 1e-7);
  EXPECT_NEAR(s.position[2], 0.03, 1e-7);
  EXPECT_NEAR(s.position[3], roll, 1e-6);
  EXPECT_NEAR(s.velocity[2], -0.3, 1e-7);
  EXPECT_NEAR(s.velocity[3], 0.5, 1e-7);
  EXPECT_TRUE(s.buttons.deadman);
  EXPECT_FALSE(s.buttons.estop);
  EXPECT_EQ(s.sequence, 1u);
  fake::device().estop = 1;
  EXPECT_TRUE(device.read().buttons.estop);
  fake::device().error = 5;
  EXPECT_EQ(device.read().status, hal::HapticLinkStatus::kFault) << "the controller's own error is a fault";
}

TEST_F(VirtuoseApiDeviceTest, AFailingReadIsALostLinkAndTheCouplingRendersNothingOnIt) {
  VirtuoseApiConfig config;
  config.couplingAtDevice = true;
  VirtuoseApiDevice device(config, clock_);
  fake::device().pose = {0.02f, 0, 0, 0, 0, 0, 1};
  ASSERT_EQ(device.read().status, hal::HapticLinkStatus::kOk);
  fake::device().failingCall = "virtGetPosition";
  EXPECT_EQ(device.read().status, hal::HapticLinkStatus::kLinkLost);
  hal::HapticCommand command;
  command.setPoint << 0.0, 0.0, 0.0, 0.0;
  ASSERT_EQ(device.write(command), hal::HapticWriteResult::kOk);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(fake::device().wrench[static_cast<std::size_t>(i)], 0.0f);
}

TEST_F(VirtuoseApiDeviceTest, SendsTheCommandsForceClampedAndHoldsTheTwoUnusedRotations) {
  VirtuoseApiConfig config;
  config.maxForce = 15.0;
  config.maxTorque = 1.0;
  config.holdStiffness = 2.0;
  config.holdDamping = 0.0;
  VirtuoseApiDevice device(config, clock_);
  const double tilt = 0.1;  // about x: the hold pushes it back
  fake::device().pose = {0, 0, 0, static_cast<float>(std::sin(tilt / 2)), 0, 0, static_cast<float>(std::cos(tilt / 2))};
  ASSERT_EQ(device.read().status, hal::HapticLinkStatus::kOk);
  hal::HapticCommand command;
  command.force << 3.0, -40.0, 0.5, 2.0;
  ASSERT_EQ(device.write(command), hal::HapticWriteResult::kOk);
  const auto& w = fake::device().wrench;
  EXPECT_FLOAT_EQ(w[0], 3.0f);
  EXPECT_FLOAT_EQ(w[1], -15.0f) << "not clamped to maxForce";
  EXPECT_FLOAT_EQ(w[2], 0.5f);
  EXPECT_NEAR(w[3], -2.0 * tilt, 1e-5) << "the tilt about x is not held";
  EXPECT_FLOAT_EQ(w[4], 0.0f);
  EXPECT_FLOAT_EQ(w[5], 1.0f) << "the roll's torque is not clamped to maxTorque";
  command.forcesEnabled = false;
  ASSERT_EQ(device.write(command), hal::HapticWriteResult::kOk);
  EXPECT_FLOAT_EQ(w[0], 0.0f);
  EXPECT_FLOAT_EQ(w[1], 0.0f);
  command.forcesEnabled = true;
  command.force[0] = std::nan("");
  EXPECT_EQ(device.write(command), hal::HapticWriteResult::kRejected);
  fake::device().failingCall = "virtSetForce";
  command.force[0] = 1.0;
  EXPECT_EQ(device.write(command), hal::HapticWriteResult::kIoError);
}

TEST_F(VirtuoseApiDeviceTest, WithTheCouplingAtTheDeviceTheSpringPullsTheHandleToTheSetPointOnlyWhileTheDeadmanIsHeld) {
  VirtuoseApiConfig config;
  config.couplingAtDevice = true;
  config.pspm.E_0 = 0.05;
  VirtuoseApiDevice device(config, clock_);
  fake::device().pose = {0.01f, 0, 0, 0, 0, 0, 1};  // 1 cm along x from the set-point 0
  hal::HapticCommand command;
  command.force << 99.0, 99.0, 99.0, 99.0;  // ignored: the device renders its own coupling
  command.setPoint.setZero();
  double pull = 0.0;
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(device.read().status, hal::HapticLinkStatus::kOk);
    ASSERT_EQ(device.write(command), hal::HapticWriteResult::kOk);
    pull = std::min(pull, double{fake::device().wrench[0]});
    EXPECT_LE(fake::device().wrench[0], 0.0f) << "the spring pushes away from the set-point";
    EXPECT_LT(std::fabs(fake::device().wrench[1]), 1e-6f);
  }
  EXPECT_LT(pull, -0.1) << "no pull towards the set-point";
  // The handle is still: the spring's K_M x 1 cm at most, no damping kick from the first
  // sample's jump away from the coupling's initial 0.
  EXPECT_GT(pull, -config.coupling.K_M[0] * 0.01 - 1e-6) << "more than K_M times the stretch";
  fake::device().deadman = 0;
  ASSERT_EQ(device.read().status, hal::HapticLinkStatus::kOk);
  ASSERT_EQ(device.write(command), hal::HapticWriteResult::kOk);
  EXPECT_EQ(fake::device().wrench[0], 0.0f) << "a released handle is pulled";
}

TEST_F(VirtuoseApiDeviceTest, AfterAFailedReadTheCouplingDoesNotTakeTheGapsTravelForOnePeriodsSpeed) {
  VirtuoseApiConfig config;
  config.couplingAtDevice = true;
  config.pspm.E_0 = 0.05;
  VirtuoseApiDevice device(config, clock_);
  hal::HapticCommand command;
  command.setPoint.setZero();
  fake::device().pose = {0.0f, 0, 0, 0, 0, 0, 1};
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(device.read().status, hal::HapticLinkStatus::kOk);
    ASSERT_EQ(device.write(command), hal::HapticWriteResult::kOk);
  }
  fake::device().failingCall = "virtGetPosition";
  ASSERT_EQ(device.read().status, hal::HapticLinkStatus::kLinkLost);
  ASSERT_EQ(device.write(command), hal::HapticWriteResult::kOk);
  fake::device().failingCall.clear();
  fake::device().pose = {0.02f, 0, 0, 0, 0, 0, 1};  // the hand moved 2 cm during the gap
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(device.read().status, hal::HapticLinkStatus::kOk);
    ASSERT_EQ(device.write(command), hal::HapticWriteResult::kOk);
    // 2 cm over one period would be 20 m/s, a 100 N damping command clamped to 15 N.
    EXPECT_GT(fake::device().wrench[0], -config.coupling.K_M[0] * 0.02 - 1e-6) << "a damping kick at sample " << k;
  }
}

}  // namespace
}  // namespace isc::drivers
