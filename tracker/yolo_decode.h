// YOLO v2 decoding (Nguyen et al. 2018, equations 4-6; Redmon & Farhadi 2017):
// per cell and anchor, a_x = sigm(t_x) + b_x, a_w = p_w e^{t_w},
// confidence = sigm(t_o) x softmax(class). Then a threshold and NMS.
#pragma once

#include <array>
#include <vector>

#include "tracker/network_spec.h"

namespace ldy::tracker {

// A box in network-input pixels, edge convention: [0, S] spans the input.
struct Detection {
  std::array<double, 4> box{};  // x0, y0, x1, y1
  double confidence = 0.0;      // objectness x class probability
  int anchor = 0;
  int cell_x = 0, cell_y = 0;
};

double sigmoid(double x);
// Intersection over union of two [x0, y0, x1, y1] boxes; 0 when either is empty.
double box_iou(const std::array<double, 4>& a, const std::array<double, 4>& b);

// `output` is one image's raw network output, CHW: anchors x (5 + classes)
// channels of grid_h x grid_w. Returns every box over `min_confidence`,
// highest confidence first (ties: lower cell index, then anchor).
std::vector<Detection> decode_yolo(const float* output, int grid_h, int grid_w, const NetworkSpec& spec,
                                   double min_confidence);

// Greedy non-maximum suppression of boxes sorted by confidence.
std::vector<Detection> non_max_suppression(const std::vector<Detection>& sorted, double iou_threshold);

// The YOLO v2 anchors by k-means with the 1 - IoU distance on (w, h) in grid
// cells (boxes aligned at their centres). Deterministic: the initial centres
// are area quantiles. Throws std::invalid_argument when there are fewer boxes
// than anchors.
std::vector<Anchor> kmeans_anchors(const std::vector<Anchor>& boxes, int count, double* mean_iou = nullptr);

}  // namespace ldy::tracker
