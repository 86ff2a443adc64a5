// Exact per-frame ground truth from the scene geometry, through the same camera
// model as the image. Conventions are documented in docs/ground_truth.md.
#pragma once

#include <string>

#include "annotations/frame_record.h"
#include "render/renderer.h"

namespace ldy::render {

// Grid of sheet points used to estimate visible_fraction (per side).
constexpr int kVisibilityGrid = 32;

annotations::FrameRecord compute_ground_truth(const RayScene& scene, const FrameRenderer& renderer,
                                              int frame, const std::string& image_name);

// Image-plane angle, degrees in [0, 360), counter-clockwise from the image +x
// axis as the image is displayed (y down): atan2(-dv, du).
double image_angle_deg(double du, double dv);

}  // namespace ldy::render
