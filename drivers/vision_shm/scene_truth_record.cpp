#include "drivers/vision_shm/scene_truth_record.hpp"

#include <bit>
#include <cmath>

#include "drivers/common/crc32.hpp"
#include "drivers/common/little_endian.hpp"

namespace isc::drivers::scene_truth {

std::uint32_t checksum(const Words& words) noexcept {
  std::array<std::uint8_t, 8 * kChecksum + 8> bytes{};
  le::Writer w(bytes.data());
  w.u64(kHeaderWord);
  for (std::size_t i = 0; i < kChecksum; ++i) w.u64(words[i]);
  return crc32(bytes.data(), bytes.size());
}

namespace {
void putPose(const vision_shm::PoseValues& pose, Words& w, std::size_t p, std::size_t q) noexcept {
  for (std::size_t i = 0; i < 3; ++i) w[p + i] = std::bit_cast<std::uint64_t>(pose.p[i]);
  for (std::size_t i = 0; i < 4; ++i) w[q + i] = std::bit_cast<std::uint64_t>(pose.q[i]);
}
bool getPose(const Words& w, std::size_t p, std::size_t q, vision_shm::PoseValues& pose) noexcept {
  bool finite = true;
  for (std::size_t i = 0; i < 3; ++i) finite = std::isfinite(pose.p[i] = std::bit_cast<double>(w[p + i])) && finite;
  for (std::size_t i = 0; i < 4; ++i) finite = std::isfinite(pose.q[i] = std::bit_cast<double>(w[q + i])) && finite;
  return finite;
}
bool unit(const vision_shm::PoseValues& pose, double tolerance) noexcept {
  const double n2 = pose.q[0] * pose.q[0] + pose.q[1] * pose.q[1] + pose.q[2] * pose.q[2] + pose.q[3] * pose.q[3];
  return std::abs(std::sqrt(n2) - 1.0) <= tolerance;
}
}  // namespace

void pack(const Values& v, Words& w) noexcept {
  putPose(v.cTo, w, kCtoP, kCtoQ);
  putPose(v.cTg, w, kCtgP, kCtgQ);
  w[kSceneTime] = std::bit_cast<std::uint64_t>(v.sceneTime);
  w[kSequence] = v.sequence;
  w[kPresence] = (v.objectPresent ? kObjectPresent : 0u) | (v.gripperPresent ? kGripperPresent : 0u);
  w[kChecksum] = checksum(w);
}

Validation unpack(const Words& w, double tolerance, Values& v) noexcept {
  if (w[kChecksum] != checksum(w)) return Validation::badChecksum;
  bool finite = getPose(w, kCtoP, kCtoQ, v.cTo);
  finite = getPose(w, kCtgP, kCtgQ, v.cTg) && finite;
  v.sceneTime = std::bit_cast<double>(w[kSceneTime]);
  if (!finite || !std::isfinite(v.sceneTime)) return Validation::nonFinite;
  if (!unit(v.cTo, tolerance) || !unit(v.cTg, tolerance)) return Validation::notUnitQuaternion;
  if ((w[kPresence] & ~(kObjectPresent | kGripperPresent)) != 0) return Validation::badPresence;
  v.sequence = w[kSequence];
  v.objectPresent = (w[kPresence] & kObjectPresent) != 0;
  v.gripperPresent = (w[kPresence] & kGripperPresent) != 0;
  return Validation::ok;
}

}  // namespace isc::drivers::scene_truth
