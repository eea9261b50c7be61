// The stand-in virtuoseAPI.h's functions, over the scripted device of fake_virtuose.hpp.
#include "fake_virtuose.hpp"

#include <algorithm>

#include "virtuoseAPI.h"

namespace isc::test::fake_virtuose {
namespace {
Device& theDevice() {
  static Device d;
  return d;
}
int lastError = 0;
char refused[] = "fake VirtuoseAPI: call refused";
char connection[] = "fake VirtuoseAPI: no controller at that address";

// Records the call; -1 when the test made it fail.
int call(const char* name) {
  Device& d = theDevice();
  d.calls.emplace_back(name);
  if (d.failingCall == name) {
    lastError = 1;
    return -1;
  }
  return 0;
}
VirtContext handle() {
  return reinterpret_cast<VirtContext>(&theDevice());
}
}  // namespace

Device& device() {
  return theDevice();
}
void reset() {
  theDevice() = Device{};
  lastError = 0;
}

}  // namespace isc::test::fake_virtuose

using isc::test::fake_virtuose::call;
using isc::test::fake_virtuose::device;
using isc::test::fake_virtuose::handle;

extern "C" {
VirtContext virtOpen(const char* nom) {
  device().calls.emplace_back("virtOpen");
  if (device().refuseOpen) {
    isc::test::fake_virtuose::lastError = 2;
    return nullptr;
  }
  device().openedAddress = nom;
  device().open = true;
  return handle();
}
int virtClose(VirtContext) {
  device().open = false;
  return call("virtClose");
}
int virtSetIndexingMode(VirtContext, unsigned short) { return call("virtSetIndexingMode"); }
int virtSetForceFactor(VirtContext, float) { return call("virtSetForceFactor"); }
int virtSetSpeedFactor(VirtContext, float) { return call("virtSetSpeedFactor"); }
int virtSetTimeStep(VirtContext, float step) {
  device().timeStep = step;
  return call("virtSetTimeStep");
}
int virtSetCommandType(VirtContext, unsigned short type) {
  device().commandType = type;
  return call("virtSetCommandType");
}
int virtSetPowerOn(VirtContext, int power) {
  device().power = power;
  return call("virtSetPowerOn");
}
int virtStartLoop(VirtContext) {
  device().looping = true;
  return call("virtStartLoop");
}
int virtStopLoop(VirtContext) {
  device().looping = false;
  return call("virtStopLoop");
}
int virtGetPosition(VirtContext, float* pos) {
  std::copy(device().pose.begin(), device().pose.end(), pos);
  return call("virtGetPosition");
}
int virtGetSpeed(VirtContext, float* speed) {
  std::copy(device().speed.begin(), device().speed.end(), speed);
  return call("virtGetSpeed");
}
int virtGetDeadMan(VirtContext, int* deadMan) {
  *deadMan = device().deadman;
  return call("virtGetDeadMan");
}
int virtGetEmergencyStop(VirtContext, int* emergencyStop) {
  *emergencyStop = device().estop;
  return call("virtGetEmergencyStop");
}
int virtGetError(VirtContext, int* error) {
  *error = device().error;
  return call("virtGetError");
}
int virtSetForce(VirtContext, float* force) {
  std::copy(force, force + 6, device().wrench.begin());
  ++device().forces;
  return call("virtSetForce");
}
int virtGetErrorCode(VirtContext) {
  return isc::test::fake_virtuose::lastError;
}
char* virtGetErrorMessage(int code) {
  return code == 2 ? isc::test::fake_virtuose::connection : isc::test::fake_virtuose::refused;
}
}
