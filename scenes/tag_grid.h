// The printed grids of the fiducial marker types a scene can put on the
// sheet instead of the landing marker, from the libraries users detect them
// with: AprilTag 36h11 (libapriltag: 10 x 10 cells with its white border, so
// the black square is 0.8 W) and OpenCV ArUco DICT_4X4_50 (4 x 4 bits, a
// black border and a one-cell white quiet zone: 8 x 8 cells, black square
// 0.75 W).
#pragma once

#include <string>

#include "render/marker_pattern.h"

namespace ldy::scenes {

// Throws std::invalid_argument for an unknown type or an id the family lacks.
render::TagGrid make_tag_grid(const std::string& type, int id);

// The side of the tag's black square as a share of the sheet width.
double tag_black_share(const std::string& type);

}  // namespace ldy::scenes
