// The YOLO v2 region loss (Darknet's region layer, as lightDenseYOLO was
// trained): squared errors summed over the grid, averaged over the batch.
//  - coordinates of the responsible anchor (the best-shaped anchor in the
//    cell holding the box centre), weighted by 2 - w h (small boxes count more);
//  - objectness of that anchor toward the IoU of its prediction (rescore),
//    as squared error (Darknet) or, as an option, binary cross-entropy;
//  - no-object for all other anchors whose best IoU with any box is under the
//    ignore threshold;
//  - class probabilities (softmax) toward one-hot; zero with one class;
//  - for the first images, every anchor's box is pulled toward its prior.
#pragma once

#include <array>
#include <vector>

#include <torch/torch.h>

#include "tracker/network_spec.h"

namespace ldy::training {

struct YoloLossOptions {
  double coord_scale = 1.0;
  double object_scale = 5.0;
  double noobject_scale = 1.0;
  double class_scale = 1.0;
  double ignore_iou = 0.6;
  // Objectness as Darknet's squared error on the sigmoid (the paper's), or as
  // binary cross-entropy on the logit (YOLO v3 and later), whose gradient
  // does not vanish when the sigmoid saturates: same targets either way.
  bool objectness_bce = true;
  int64_t prior_images = 12800;  // Darknet's warm-up toward the priors
  double prior_scale = 0.01;
};

struct YoloLoss {
  torch::Tensor total;  // the scalar to minimise
  double coord = 0, object = 0, noobject = 0, classes = 0, prior = 0;
  double mean_responsible_iou = 0;  // over the batch's boxes; 0 when there are none
  int boxes = 0;
};

// `output`: N x anchors*(5+classes) x H x W raw network outputs. `boxes`: per
// image, marker boxes in input pixels (edge convention).
YoloLoss yolo_v2_loss(const torch::Tensor& output, const std::vector<std::vector<std::array<double, 4>>>& boxes,
                      const tracker::NetworkSpec& spec, const YoloLossOptions& options, int64_t images_seen);

}  // namespace ldy::training
