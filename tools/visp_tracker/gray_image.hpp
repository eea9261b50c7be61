#pragma once
// An 8-bit grey image, row-major, width × height bytes: what the simulated camera renders
// and the tracker reads, without ViSP's types in the interface (vpImage<unsigned char>
// holds the same bytes; visp_image.hpp converts).
#include <cstdint>
#include <vector>

namespace isc::visp {

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< pixels[row * width + column]

  GrayImage() = default;
  GrayImage(int w, int h, std::uint8_t value = 0)
      : width(w), height(h), pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), value) {}
  std::uint8_t at(int row, int column) const noexcept {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(column)];
  }
};

}  // namespace isc::visp
