#include "tools/visp_tracker/tag_texture.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace isc::visp {

TagTexture tag36h11Texture(int id, int texelsPerCell, int black, int white) {
  // libapriltag's tables, not ViSP's embedded copy: ViSP 3.5 detects but does not draw tags.
  std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> family(tag36h11_create(), tag36h11_destroy);
  if (id < 0 || static_cast<std::uint32_t>(id) >= family->ncodes) {
    throw std::invalid_argument("tag36h11 has no code " + std::to_string(id));
  }
  std::unique_ptr<image_u8_t, void (*)(image_u8_t*)> cells(apriltag_to_image(family.get(), id), image_u8_destroy);
  TagTexture t;
  t.cells = family->total_width;
  t.blackCells = family->width_at_border;
  t.image = GrayImage(cells->width * texelsPerCell, cells->height * texelsPerCell);
  for (int r = 0; r < t.image.height; ++r) {
    for (int c = 0; c < t.image.width; ++c) {
      const std::uint8_t v = cells->buf[(r / texelsPerCell) * cells->stride + c / texelsPerCell];
      t.image.pixels[static_cast<std::size_t>(r) * static_cast<std::size_t>(t.image.width) +
                     static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(v < 128 ? black : white);
    }
  }
  return t;
}

}  // namespace isc::visp
