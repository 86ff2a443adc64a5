// The landing marker's geometry (../shared/reference/marker.md), in units of
// the sheet width W, origin at the sheet centre, x right and y up seen from
// above, angles counter-clockwise from +x. The renderer draws it
// (render/marker_pattern.h) and the tracker fits it (tracker/marker_fit.h):
// one description for both.
#pragma once

#include <cmath>

namespace ldy::annotations {

struct MarkerGeometry {
  static constexpr double kCentreDiscRadius = 0.10;  // white (black in the wedge)
  static constexpr double kRingOuterRadius = 0.28;   // black ring (white in the wedge)
  static constexpr double kOuterDiscRadius = 0.49;   // white disc (black in the wedge); dark grey corners outside
  static constexpr double kSpokeHalfWidth = 0.0075;  // eight spokes at 0, 45, ..., 315 degrees
  static constexpr double kWedgeStartDeg = 45.0;
  static constexpr double kWedgeEndDeg = 90.0;
  static constexpr double kDirectionDeg = 67.5;  // wedge bisector: the marker's direction
};

enum class MarkerInk { kWhite, kBlack, kDarkGrey };

// The ink at sheet point (x, y), |x|, |y| <= 0.5: zones alternate white,
// black, white out to the outer disc; the wedge (45-90 degrees) inverts every
// zone and a spoke inverts whatever it crosses. with_wedge = false gives the
// decoy (the same rings and spokes, no wedge).
inline MarkerInk marker_ink(double x, double y, bool with_wedge = true) {
  using G = MarkerGeometry;
  constexpr double kInvSqrt2 = 0.70710678118654752;
  const bool wedge = with_wedge && x >= 0.0 && y > x;
  const double r2 = x * x + y * y;
  if (r2 >= G::kOuterDiscRadius * G::kOuterDiscRadius) return wedge ? MarkerInk::kWhite : MarkerInk::kDarkGrey;
  bool white = r2 < G::kCentreDiscRadius * G::kCentreDiscRadius || r2 >= G::kRingOuterRadius * G::kRingOuterRadius;
  if (wedge) white = !white;
  const bool spoke = std::abs(y) < G::kSpokeHalfWidth || std::abs(x) < G::kSpokeHalfWidth ||
                     std::abs(x - y) * kInvSqrt2 < G::kSpokeHalfWidth ||
                     std::abs(x + y) * kInvSqrt2 < G::kSpokeHalfWidth;
  if (spoke) white = !white;
  return white ? MarkerInk::kWhite : MarkerInk::kBlack;
}

}  // namespace ldy::annotations
