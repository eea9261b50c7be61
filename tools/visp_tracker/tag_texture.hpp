#pragma once
// The printed image of one tag36h11 tag, from AprilTag 3's own family tables
// (libapriltag's apriltag_to_image: the white outer ring, the black ring, the data cells),
// enlarged so that each cell is `texelsPerCell` texels: the texture vpImageSimulator maps
// onto the tag's plane. Row 0 is the top of the printed tag.
#include "tools/visp_tracker/gray_image.hpp"

namespace isc::visp {

struct TagTexture {
  GrayImage image;
  int cells = 0;        ///< cells across the whole printed tag (10 for tag36h11)
  int blackCells = 0;   ///< cells across the black square, the tag's size (8 for tag36h11)
};

/// Throws std::invalid_argument for an id that is not a tag36h11 code.
TagTexture tag36h11Texture(int id, int texelsPerCell, int black, int white);

}  // namespace isc::visp
