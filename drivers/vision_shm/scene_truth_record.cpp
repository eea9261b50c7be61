#include "drivers/vision_shm/scene_truth_record.hpp"

#include <bit>
#include <cmath>


namespace isc::drivers::scene_truth {

std::uint32_t checksum(const Words& words) noexcept {
  return vision_shm::recordChecksum<kChecksum>(kHeaderWord, words);
}

using vision_shm::getPose;
using vision_shm::putPose;

void pack(const Values& v, Words& w) noexcept {
  putPose(v.cTo, w, kCtoP, kCtoQ);
  putPose(v.cTg, w, kCtgP, kCtgQ);
  w[kSceneTime] = std::bit_cast<std::uint64_t>(v.sceneTime);
  w[kSequence] = v.sequence;
  w[kPresence] = (v.objectPresent ? kObjectPresent : 0u) | (v.gripperPresent ? kGripperPresent : 0u);
  w[kChecksum] = checksum(w);
}

Validation unpack(const Words& w, double tolerance, Values& v) noexcept {
  if (w[kChecksum] != checksum(w)) return Validation::kBadChecksum;
  bool finite = getPose(w, kCtoP, kCtoQ, v.cTo);
  finite = getPose(w, kCtgP, kCtgQ, v.cTg) && finite;
  v.sceneTime = std::bit_cast<double>(w[kSceneTime]);
  if (!finite || !std::isfinite(v.sceneTime)) return Validation::kNonFinite;
  if (!vision_shm::unitQuaternion(v.cTo, tolerance) || !vision_shm::unitQuaternion(v.cTg, tolerance)) {
    return Validation::kNotUnitQuaternion;
  }
  if ((w[kPresence] & ~(kObjectPresent | kGripperPresent)) != 0) return Validation::kBadPresence;
  v.sequence = w[kSequence];
  v.objectPresent = (w[kPresence] & kObjectPresent) != 0;
  v.gripperPresent = (w[kPresence] & kGripperPresent) != 0;
  return Validation::kOk;
}

}  // namespace isc::drivers::scene_truth
