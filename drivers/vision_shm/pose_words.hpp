#pragma once
// How the vision and the scene truth records hold a pose and are checksummed: one set of rules
// for both (poses as the bit patterns of doubles, p then the quaternion w, x, y, z; the CRC-32 of
// the header word and the words before the checksum, as little-endian bytes).
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "drivers/common/crc32.hpp"
#include "drivers/common/little_endian.hpp"

namespace isc::drivers::vision_shm {

struct PoseValues {
  std::array<double, 3> p{};            ///< m
  std::array<double, 4> q{1, 0, 0, 0};  ///< w, x, y, z
};

template <std::size_t N>
void putPose(const PoseValues& pose, std::array<std::uint64_t, N>& w, std::size_t p, std::size_t q) noexcept {
  for (std::size_t i = 0; i < 3; ++i) w[p + i] = std::bit_cast<std::uint64_t>(pose.p[i]);
  for (std::size_t i = 0; i < 4; ++i) w[q + i] = std::bit_cast<std::uint64_t>(pose.q[i]);
}

/// false when a value is not finite (every value is still read).
template <std::size_t N>
bool getPose(const std::array<std::uint64_t, N>& w, std::size_t p, std::size_t q, PoseValues& pose) noexcept {
  bool finite = true;
  for (std::size_t i = 0; i < 3; ++i) finite = std::isfinite(pose.p[i] = std::bit_cast<double>(w[p + i])) && finite;
  for (std::size_t i = 0; i < 4; ++i) finite = std::isfinite(pose.q[i] = std::bit_cast<double>(w[q + i])) && finite;
  return finite;
}

inline bool unitQuaternion(const PoseValues& pose, double tolerance) noexcept {
  const double n2 = pose.q[0] * pose.q[0] + pose.q[1] * pose.q[1] + pose.q[2] * pose.q[2] + pose.q[3] * pose.q[3];
  return std::abs(std::sqrt(n2) - 1.0) <= tolerance;
}

/// CRC-32 of headerWord and words[0, count) as little-endian bytes.
template <std::size_t count, std::size_t N>
std::uint32_t recordChecksum(std::uint64_t headerWord, const std::array<std::uint64_t, N>& words) noexcept {
  static_assert(count <= N);
  std::array<std::uint8_t, 8 * count + 8> bytes{};
  le::Writer w(bytes.data());
  w.u64(headerWord);
  for (std::size_t i = 0; i < count; ++i) w.u64(words[i]);
  return crc32(bytes.data(), bytes.size());
}

}  // namespace isc::drivers::vision_shm
