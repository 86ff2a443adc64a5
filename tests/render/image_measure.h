// Measurements made on rendered images, independent of the ground-truth code:
// they look only at pixels. Used to check the ground truth against the image.
#pragma once

#include <Eigen/Core>

#include "render/renderer.h"
#include "render/scene_description.h"

namespace ldy::testing {

// A test scene: one frame at the given altitude over a uniform ground, the
// camera straight down, no shadows, 16 samples per pixel.
render::SceneDescription still_scene(double altitude_m, double marker_yaw_deg = 0.0,
                                     Eigen::Vector2d camera_offset_m = Eigen::Vector2d::Zero(),
                                     double camera_yaw_deg = 0.0);

// Renders frame 0 of a scene.
render::LinearImage render_still(const render::SceneDescription& scene);

// Bilinear luminance at continuous pixel (x, y), OpenCV pixel centres.
double sample_luma(const render::LinearImage& image, double x, double y);

struct Circle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
  int edge_points = 0;
};

// Finds the circular edge near radius_guess around guess (the marker's ring at
// 0.28 W: black inside, white outside, inverted in the wedge) on 180 radial
// profiles, and fits a circle to the sub-pixel edge points (Kasa fit, outliers
// rejected), re-centring a few times.
Circle fit_edge_circle(const render::LinearImage& image, Eigen::Vector2d guess, double radius_guess);

// Direction as Profile Checker v2 defines it: threshold the circular profile
// at (max + min) / 2 and return the middle of the longest dark arc, as an
// image angle (degrees CCW from +x as displayed).
double measure_direction_deg(const render::LinearImage& image, const Eigen::Vector2d& centre,
                             double radius_px);

}  // namespace ldy::testing
