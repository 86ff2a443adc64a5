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

// v2's heuristics. W is the marker sheet's width; the marker's geometry is in
// marker.md (outer disc radius 0.49 W, wedge 45 degrees wide).
struct ProfileCheckerV2Params {
  double min_box_px = 8.0;            // smaller boxes (either side) are not checked
  double crop_margin = 0.1;           // of the box's longer side, added around it
  double threshold_block_divisor = 4.0;  // adaptive threshold block = box width / this (odd, >= 3)
  double threshold_offset = -2.0;     // adaptiveThreshold's C: a pixel is white above its block mean + 2
  double kernel_divisor = 50.0;       // opening and dilation kernel = box width / this (odd, >= 3)
  double min_disc_area = 0.1;         // the outer disc's component: at least this share of the box
  double disc_radius_w = 0.49;        // the outer disc's radius, in W
  double edge_band_min = 0.85;        // outline points between these shares of the radius fit the circle
  double edge_band_max = 1.15;
  int refit_iterations = 4;
  double wedge_sector_deg = 40.0;     // outline points this close to the wedge's direction are left out
  double min_radius_of_box = 0.2;     // the fitted radius: above this share of the box's shorter side
  double max_radius_of_box = 0.6;     //   ... and below this share of its longer side
  double profile_radius_w = 0.4;      // the direction profile's radius, in W
  double min_contrast = 20.0;         // grey levels between the profile's max and min
  double min_wedge_deg = 25.0;        // the black arc counts as the wedge between these lengths
  double max_wedge_deg = 80.0;
  double wedge_deg = 45.0;            // its true length; confidence falls to 0 at +-confidence_span_deg
  double confidence_span_deg = 35.0;
};

// v1's heuristics.
struct ProfileCheckerV1Params {
  double min_box_px = 8.0;
  double radius_of_box = 0.19;        // the profile circle, in the box's mean side: inside the black ring (0.10-0.28 W)
  int grid_steps = 8;                 // candidate centres: (2 steps + 1)^2 on a grid ...
  double reach_of_box = 0.12;         //   ... reaching this share of the box around its centre
  int samples = 360;                  // profile samples
  // A spoke is 0.015 W wide: 4.5 degrees at this radius; the slivers where a
  // spoke borders the wedge are shorter than this, and merge into their neighbours.
  double min_sub_profile_deg = 2.5;
  int sub_profiles = 14;              // 7 black, 6 white spokes, the white wedge
  int spokes = 6;
  double min_contrast = 20.0;
  double max_spoke_deg = 15.0;        // a white run shorter than this is a spoke ...
  double max_wedge_deg = 75.0;        //   ... one shorter than this the wedge
  double max_spread_deg = 10.0;       // the black runs' standard deviation
  double distance_weight = 0.01;      // score = -spread - weight * grid distance from the box centre
  double confidence_span_deg = 20.0;  // confidence = 1 - spread / this
};

// `gray` is the 8-bit gray frame; `box` is the detected box in image pixels
// (x0, y0, x1, y1, pixel centres).
ProfileResult profile_checker_v2(const cv::Mat& gray, const std::array<double, 4>& box,
                                 const ProfileCheckerV2Params& params = {});
ProfileResult profile_checker_v1(const cv::Mat& gray, const std::array<double, 4>& box,
                                 const ProfileCheckerV1Params& params = {});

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
