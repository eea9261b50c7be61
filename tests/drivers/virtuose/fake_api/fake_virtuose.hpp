#pragma once
// The scripted device behind the stand-in virtuoseAPI.h: what the test sets (the handle's
// pose and speed, the buttons, a failing call) and what the backend did (its calls in
// order, the last wrench, power). One device at a time, reset by each test.
#include <array>
#include <string>
#include <vector>

namespace isc::test::fake_virtuose {

struct Device {
  // Set by the test.
  std::array<float, 7> pose{0, 0, 0, 0, 0, 0, 1};  ///< x y z, qx qy qz qw
  std::array<float, 6> speed{};
  int deadman = 1;
  int estop = 0;
  int error = 0;
  bool refuseOpen = false;
  std::string failingCall;  ///< this API function returns -1 (and sets the error code)
  // Seen by the test.
  std::vector<std::string> calls;
  std::string openedAddress;
  std::array<float, 6> wrench{};
  int forces = 0;  ///< virtSetForce calls
  int power = 0;
  bool looping = false;
  bool open = false;
  unsigned short commandType = 0;
  float timeStep = 0.0f;
};

Device& device();
void reset();

}  // namespace isc::test::fake_virtuose
