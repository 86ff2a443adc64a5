// The 1 m x 1 m landing marker of ../shared/reference/marker.md, evaluated from
// its exact vector description (no bitmap), with area filtering for distance.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "annotations/marker_geometry.h"

namespace ldy::render {

// A square fiducial printed on the sheet instead of the landing marker
// (AprilTag, ArUco): `cells` x `cells` squares covering the whole sheet, row
// 0 at the top (+y), each white (1) or black (0). The grid includes the
// tag's white quiet zone; scenes/ builds it from the tag libraries.
struct TagGrid {
  int cells = 0;               // 0: the landing marker
  std::vector<uint8_t> white;  // cells * cells, row-major
};

// Reflectances of the matte print (linear, 0..1).
struct MarkerInks {
  double white = 0.85;
  double black = 0.04;
  double dark_grey = 0.18;
};

// Geometry in units of the sheet width W (annotations/marker_geometry.h).
using MarkerGeometry = annotations::MarkerGeometry;

class MarkerPattern {
 public:
  // with_wedge = false draws the decoy of the paper's section 4.2.3: the same
  // rings and spokes, no direction wedge.
  explicit MarkerPattern(const MarkerInks& inks = {}, bool with_wedge = true, TagGrid tag = {})
      : inks_(inks), with_wedge_(with_wedge), tag_(std::move(tag)) {}

  // Reflectance at sheet coordinates (x, y) in units of W, origin at the sheet
  // centre, x right and y up seen from above. Outside |x|, |y| <= 0.5 returns -1.
  double albedo(double x, double y) const;

  // Mean reflectance over the parallelogram footprint centred at (x, y) spanned
  // by +-0.5 * (du, dv), all in units of W. Points off the sheet are ignored.
  // The footprint is subdivided finely enough to resolve the spokes.
  double filtered_albedo(double x, double y, double du_x, double du_y, double dv_x,
                         double dv_y) const;

  // filtered_albedo at kMarkerLanes points, the same values. The common case
  // at close range, a footprint finer than the spokes on the landing marker,
  // runs in SIMD lanes; other points take filtered_albedo.
  static constexpr int kMarkerLanes = 16;
  void filtered_albedo_lanes(const float* x, const float* y, const float* du_x, const float* du_y,
                             const float* dv_x, const float* dv_y, float* out) const;

  // Mean reflectance of the whole sheet, by dense numerical integration.
  double mean_albedo() const;

  const MarkerInks& inks() const { return inks_; }

 private:
  MarkerInks inks_;
  bool with_wedge_ = true;
  TagGrid tag_;
};

}  // namespace ldy::render
