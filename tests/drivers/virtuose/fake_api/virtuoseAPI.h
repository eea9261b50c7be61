/* A stand-in for Haption's virtuoseAPI.h: the subset of the VirtuoseAPI that
 * drivers/virtuose/virtuose_api_device.cpp calls, declared with the types of the vendor's
 * documented C API (VirtuoseAPI reference manual), so that the backend is compiled and
 * tested on every build although the SDK (closed, not redistributable) is not here.
 * fake_virtuose.cpp implements it as a scripted device (fake_virtuose.hpp).
 * It is not the SDK: a deployment builds against Haption's header and library
 * (ISC_WITH_VIRTUOSE_API=ON, VIRTUOSE_API_DIR; docs/deploy.md). */
#ifndef ISC_TEST_FAKE_VIRTUOSE_API_H
#define ISC_TEST_FAKE_VIRTUOSE_API_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct VirtContextS* VirtContext;

enum VirtCommandType {
  COMMAND_TYPE_NONE,
  COMMAND_TYPE_IMPEDANCE,
  COMMAND_TYPE_VIRTMECH
};

enum VirtIndexingType {
  INDEXING_ALL,
  INDEXING_TRANS,
  INDEXING_NONE
};

VirtContext virtOpen(const char* nom);
int virtClose(VirtContext VC);
int virtSetIndexingMode(VirtContext VC, unsigned short indexing_mode);
int virtSetForceFactor(VirtContext VC, float force_factor);
int virtSetSpeedFactor(VirtContext VC, float speed_factor);
int virtSetTimeStep(VirtContext VC, float step);
int virtSetCommandType(VirtContext VC, unsigned short type);
int virtSetPowerOn(VirtContext VC, int power);
int virtStartLoop(VirtContext VC);
int virtStopLoop(VirtContext VC);
int virtGetPosition(VirtContext VC, float* pos);
int virtGetSpeed(VirtContext VC, float* speed);
int virtGetDeadMan(VirtContext VC, int* dead_man);
int virtGetEmergencyStop(VirtContext VC, int* emergency_stop);
int virtGetError(VirtContext VC, int* error);
int virtSetForce(VirtContext VC, float* force);
int virtGetErrorCode(VirtContext VC);
char* virtGetErrorMessage(int code);

#ifdef __cplusplus
}
#endif

#endif
