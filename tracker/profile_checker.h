// Profile Checker v2 (Nguyen et al. 2018, section 3.3) and v1 (Nguyen et al.
// 2017): the marker's centre and direction from the pixels of a detected box.
//
// v2, for large boxes: adaptive mean threshold (block = a quarter of the box
// width), opening, dilation; the geometric centre of the outer white disc;
// then a circular profile of radius 0.4 W thresholded at (max + min) / 2,
// whose black arc P..Q is the direction wedge; the direction points from the
// centre O to the arc's midpoint K.
//
// v1: a circle of fixed radius inside the black ring (0.19 of the box width),
// thresholded the same way, must split into 14 sub-profiles (7 black between
// the spokes, 6 white spokes and the white wedge); the centre is the candidate
// near the box centre whose profile does so most evenly, and the direction is
// the midpoint of the longest white sub-profile.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace ldy::tracker {

struct ProfileResult {
  bool found = false;                   // a marker centre was measured
  std::array<double, 2> center_px{};    // OpenCV pixel centres
  std::optional<double> direction_deg;  // image angle (CCW as displayed), or unknown
  double direction_confidence = 0.0;    // 0..1: how wedge-like the arc was
  double marker_width_px = 0.0;         // estimated sheet width
  int sub_profiles = 0;                 // runs in the thresholded profile
};

// `gray` is the 8-bit gray frame; `box` is the detected box in image pixels
// (x0, y0, x1, y1, pixel centres).
ProfileResult profile_checker_v2(const cv::Mat& gray, const std::array<double, 4>& box);
ProfileResult profile_checker_v1(const cv::Mat& gray, const std::array<double, 4>& box);

// The circular-profile rule shared by both versions: `samples` values of
// `gray` (bilinear) on the circle, thresholded at (max + min) / 2. Returns the
// midpoint angle (degrees, image convention) and length (degrees) of the
// longest run of `dark` (true) or bright samples, and the number of runs.
struct ProfileRun {
  bool dark = false;
  double start_deg = 0.0, length_deg = 0.0;
};
struct ProfileArc {
  double mid_deg = 0.0;     // of the longest run of the asked colour
  double length_deg = 0.0;
  int runs = 0;
  double contrast = 0.0;    // max - min
  std::vector<ProfileRun> all_runs;
};
// Runs shorter than `min_run_deg` (a spoke's edge caught on the circle) are
// merged into their neighbours before counting.
ProfileArc circular_profile(const cv::Mat& gray, double cx, double cy, double radius, bool dark, int samples = 720,
                            double min_run_deg = 0.0);

}  // namespace ldy::tracker
