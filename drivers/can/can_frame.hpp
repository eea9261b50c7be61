#pragma once
// A classic CAN 2.0A/B data frame as the drivers see it (not the kernel's struct).
#include <array>
#include <cstdint>

namespace isc::drivers {

struct CanFrame {
  std::uint32_t id = 0;  ///< 11-bit identifier (29-bit when extended)
  std::uint8_t dlc = 0;  ///< 0..8 data bytes
  bool extended = false;
  std::array<std::uint8_t, 8> data{};
};

}  // namespace isc::drivers
