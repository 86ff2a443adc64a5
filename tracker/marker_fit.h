// The marker's centre, scale and rotation from a detected box of any size
// from about 12 px up: the known pattern (annotations/marker_geometry.h) fitted
// to the pixels at sub-pixel positions, made for resolutions where Profile
// Checker v2's thresholds and morphology (tuned for 150 px boxes) fail.
//
// 1. Centre and scale: a search around the box for the best match of the
//    pattern's rotation-free radial profile (bright centre disc, dark ring,
//    bright outer disc), on an image blurred to a few percent of the box.
// 2. Rotation: the direction wedge inverts the ring and the outer disc over
//    45 degrees; the circular profile (ring minus outer disc) peaks there.
// 3. Gauss-Newton on the whole pattern (the three inks blurred to the image's
//    blur, gain and offset of each solved linearly, Huber weights against
//    clutter and covers): centre, scale and rotation, coarse then fine blur.
// 4. Direction confidence: the fitted pattern against itself turned by each
//    other multiple of 45 degrees (where the rings and spokes match again and
//    only the wedge does not); 1 - best / second-best residual. A decoy (no
//    wedge) scores near 0, and a heading 180 degrees off is never the best.
#pragma once

#include <array>
#include <optional>

#include <opencv2/core.hpp>

namespace ldy::tracker {

struct MarkerFitOptions {
  double min_box_px = 12.0;                // smaller boxes are not fitted
  double min_contrast = 12.0;              // fitted white minus black, gray levels
  double max_relative_residual = 0.45;     // robust RMS residual / contrast (markers 0.02-0.04, a decoy 0.35)
  double min_direction_confidence = 0.3;   // a direction below it is not reported
  int iterations = 10;                     // Gauss-Newton steps per blur level
};

struct MarkerFit {
  bool found = false;
  std::array<double, 2> center_px{};       // OpenCV pixel centres
  double width_px = 0.0;                   // the sheet's width W
  double rotation_deg = 0.0;               // the sheet's x axis, image angle (CCW as displayed)
  std::optional<double> direction_deg;     // the wedge bisector, image angle; unknown below confidence
  double direction_confidence = 0.0;       // 0..1
  double contrast = 0.0;                   // white minus black, gray levels
  double relative_residual = 0.0;          // robust RMS residual / contrast
};

// The part of the frame fit_marker reads for a box (clipped to `frame`).
cv::Rect marker_fit_region(const std::array<double, 4>& box, const cv::Size& frame);

// `gray` is the 8-bit frame (the mean of R, G and B); `box` the detected box
// (x0, y0, x1, y1, pixel centres). Pixels off the frame are not used.
MarkerFit fit_marker(const cv::Mat& gray, const std::array<double, 4>& box, const MarkerFitOptions& options = {});

// The wedge seen round the circle, for markers too small for the fit to find
// it on one frame (7-20 px, where it is 1-3 px across): at the centre and
// width of the fit's step 1, the ring (0.15-0.23 W) and the outer disc
// (0.34-0.44 W) averaged in each of kWedgeBins sectors. Inside the wedge the
// ring turns white and the disc black; a decoy (the rings, no wedge) is flat,
// and a shadow across a look-alike darkens its disc but leaves its ring dark.
inline constexpr int kWedgeBins = 32;
struct WedgeProfile {
  bool valid = false;
  std::array<double, 2> center_px{};
  double width_px = 0.0;
  double contrast = 0.0;                  // outer disc minus ring, gray levels (medians over the sectors)
  std::array<double, kWedgeBins> ring{};  // sector k: image angles k..k+1 x 360/kWedgeBins (CCW as displayed)
  std::array<double, kWedgeBins> disc{};
};
WedgeProfile wedge_profile(const cv::Mat& gray, const std::array<double, 4>& box);

// The 45-degree window where the profile (or a sum of profiles) turns most,
// and how much: the ring's rise and the disc's fall there against the other
// sectors, over the contrast (a rendered marker about 0.8 each, a decoy near
// 0); each in units of the other sectors' scatter, and the smaller of those;
// and the window's middle (image angle, degrees), the marker's direction.
struct WedgeStrength {
  double ring_rise = 0.0;
  double disc_fall = 0.0;
  double ring_z = 0.0;
  double disc_z = 0.0;
  double z = 0.0;
  double direction_deg = 0.0;
};
WedgeStrength wedge_strength(const WedgeProfile& profile);

}  // namespace ldy::tracker
