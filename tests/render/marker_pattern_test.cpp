#include "render/marker_pattern.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

namespace ldy::render {
namespace {

double at_polar(const MarkerPattern& m, double r, double deg) {
  return m.albedo(r * std::cos(deg * M_PI / 180), r * std::sin(deg * M_PI / 180));
}

TEST(MarkerPattern, ZonesFollowTheSpecification) {
  const MarkerPattern m;
  const MarkerInks ink;
  // Away from spokes (22.5 deg) and outside the wedge.
  EXPECT_EQ(at_polar(m, 0.05, 22.5), ink.white);     // centre disc
  EXPECT_EQ(at_polar(m, 0.20, 22.5), ink.black);     // ring
  EXPECT_EQ(at_polar(m, 0.40, 22.5), ink.white);     // outer disc
  EXPECT_EQ(m.albedo(0.48, 0.30), ink.dark_grey);    // corner, r >= 0.49
  // Inside the wedge (67.5 deg) everything is inverted.
  EXPECT_EQ(at_polar(m, 0.05, 67.5), ink.black);
  EXPECT_EQ(at_polar(m, 0.20, 67.5), ink.white);
  EXPECT_EQ(at_polar(m, 0.40, 67.5), ink.black);
  EXPECT_EQ(m.albedo(0.45, 0.49), ink.white);        // wedge corner
  EXPECT_LT(m.albedo(0.6, 0.0), 0.0);                // off the sheet
}

TEST(MarkerPattern, SpokesInvertTheZoneTheyCross) {
  const MarkerPattern m;
  const MarkerInks ink;
  for (double deg : {0.0, 135.0, 180.0, 225.0, 270.0, 315.0}) {
    EXPECT_EQ(at_polar(m, 0.40, deg), ink.black) << deg;  // dark on the white disc
    EXPECT_EQ(at_polar(m, 0.20, deg), ink.white) << deg;  // white on the black ring
  }
  // Spokes end at the outer disc's edge.
  EXPECT_EQ(at_polar(m, 0.495, 0.0), ink.dark_grey);
}

TEST(MarkerPattern, CircleAtPointFourHasOneBlackArcAroundTheDirection) {
  const MarkerPattern m;
  // Sample r = 0.4 W every half degree, ignore the thin spokes by taking the
  // longest dark run; its middle must be the 67.5 deg direction.
  int best_len = 0, best_mid = 0, run = 0;
  for (int i = 0; i < 720 * 2; ++i) {
    const double deg = (i % 720) * 0.5;
    if (at_polar(m, 0.4, deg) < 0.5) {
      ++run;
      if (run > best_len && run <= 720) {
        best_len = run;
        best_mid = i - run / 2;
      }
    } else {
      run = 0;
    }
  }
  EXPECT_NEAR((best_mid % 720) * 0.5, MarkerGeometry::kDirectionDeg, 1.0);
  // The boundary spokes turn white inside the wedge: 45 deg less two half spokes.
  EXPECT_NEAR(best_len * 0.5, 45.0 - 2 * 1.07, 1.0);
}

TEST(MarkerPattern, FilteringPreservesTheMeanAndBlursSpokes) {
  const MarkerPattern m;
  const MarkerInks ink;
  // A footprint wider than a spoke mixes black and white across it.
  const double on_spoke = m.filtered_albedo(0.40, 0.0, 0.04, 0, 0, 0.04);
  EXPECT_GT(on_spoke, ink.black + 0.1);
  EXPECT_LT(on_spoke, ink.white - 0.1);
  // A tiny footprint returns the point value.
  EXPECT_EQ(m.filtered_albedo(0.40, 0.0, 1e-4, 0, 0, 1e-4), ink.black);
  const double mean = m.mean_albedo();
  EXPECT_GT(mean, ink.black);
  EXPECT_LT(mean, ink.white);
}

TEST(MarkerPattern, LanesGiveFilteredAlbedosValues) {
  // Points on and off the sheet, on spoke and zone edges, with footprints
  // finer than the spokes (the lane path) and coarser (filtered_albedo's own).
  const MarkerPattern marker, decoy(MarkerInks{}, false);
  constexpr int kLanes = MarkerPattern::kMarkerLanes;
  uint32_t state = 12345;
  auto uniform = [&](float lo, float hi) {
    state = state * 1664525u + 1013904223u;
    return lo + (hi - lo) * float(state >> 8) * (1.0f / 16777216.0f);
  };
  int lane_points = 0;
  for (int round = 0; round < 400; ++round) {
    float x[kLanes], y[kLanes], ux[kLanes], uy[kLanes], vx[kLanes], vy[kLanes], got[kLanes];
    for (int k = 0; k < kLanes; ++k) {
      const bool on_edge = k % 4 == 0;  // exactly on a spoke's edge or a zone's radius
      x[k] = on_edge ? float(MarkerGeometry::kSpokeHalfWidth) : uniform(-0.6f, 0.6f);
      y[k] = on_edge ? float(MarkerGeometry::kRingOuterRadius) : uniform(-0.6f, 0.6f);
      const float scale = round % 3 == 0 ? 0.03f : 0.005f;  // coarse or fine
      ux[k] = uniform(-scale, scale);
      uy[k] = uniform(-scale, scale);
      vx[k] = uniform(-scale, scale);
      vy[k] = uniform(-scale, scale);
      lane_points += std::max(std::hypot(ux[k], uy[k]), std::hypot(vx[k], vy[k])) <= MarkerGeometry::kSpokeHalfWidth;
    }
    for (const MarkerPattern* pattern : {&marker, &decoy}) {
      pattern->filtered_albedo_lanes(x, y, ux, uy, vx, vy, got);
      for (int k = 0; k < kLanes; ++k)
        ASSERT_EQ(got[k], float(pattern->filtered_albedo(x[k], y[k], ux[k], uy[k], vx[k], vy[k])))
            << "round " << round << " lane " << k << " at (" << x[k] << ", " << y[k] << ")";
    }
  }
  EXPECT_GT(lane_points, 2000);  // the lane path itself was exercised
}

}  // namespace
}  // namespace ldy::render
