#include "training/yolo_loss.h"

#include <algorithm>
#include <cmath>

#include "tracker/yolo_decode.h"

namespace ldy::training {

namespace {

double centred_iou(double w1, double h1, double w2, double h2) {
  const double inter = std::min(w1, w2) * std::min(h1, h2);
  return inter / (w1 * h1 + w2 * h2 - inter);
}

}  // namespace

YoloLoss yolo_v2_loss(const torch::Tensor& output, const std::vector<std::vector<std::array<double, 4>>>& boxes,
                      const tracker::NetworkSpec& spec, const YoloLossOptions& options, int64_t images_seen) {
  const int64_t n = output.size(0), grid_h = output.size(2), grid_w = output.size(3);
  const int64_t anchors = static_cast<int64_t>(spec.anchors.size()), fields = spec.outputs_per_anchor();
  TORCH_CHECK(output.size(1) == anchors * fields, "yolo loss: output channels do not match the network spec");
  TORCH_CHECK(static_cast<int64_t>(boxes.size()) == n, "yolo loss: one box list per image");
  const double stride = tracker::NetworkSpec::kStride;

  const torch::Tensor out = output.view({n, anchors, fields, grid_h, grid_w});
  const torch::Tensor x = torch::sigmoid(out.select(2, 0));
  const torch::Tensor y = torch::sigmoid(out.select(2, 1));
  const torch::Tensor w = out.select(2, 2);
  const torch::Tensor h = out.select(2, 3);
  const torch::Tensor objectness = torch::sigmoid(out.select(2, 4));

  // Predicted boxes in grid cells, without gradient, for the IoU terms.
  torch::Tensor pred;  // n x A x H x W x 4 as x0, y0, x1, y1
  {
    torch::NoGradGuard no_grad;
    std::vector<float> anchor_w, anchor_h;
    for (const auto& a : spec.anchors) anchor_w.push_back(a.width_cells), anchor_h.push_back(a.height_cells);
    const auto aw = torch::tensor(anchor_w).view({1, anchors, 1, 1});
    const auto ah = torch::tensor(anchor_h).view({1, anchors, 1, 1});
    const auto gx = torch::arange(grid_w, torch::kFloat32).view({1, 1, 1, grid_w});
    const auto gy = torch::arange(grid_h, torch::kFloat32).view({1, 1, grid_h, 1});
    const auto cx = x.detach() + gx, cy = y.detach() + gy;
    const auto pw = aw * torch::exp(w.detach().clamp_max(20.0)), ph = ah * torch::exp(h.detach().clamp_max(20.0));
    pred = torch::stack({cx - pw / 2, cy - ph / 2, cx + pw / 2, cy + ph / 2}, -1).contiguous();
  }

  const auto shape = std::vector<int64_t>{n, anchors, grid_h, grid_w};
  std::vector<float> responsible(n * anchors * grid_h * grid_w, 0.0f), noobject(responsible.size(), 1.0f);
  std::vector<float> target_x(responsible.size(), 0.0f), target_y = target_x, target_w = target_x,
                                                          target_h = target_x, target_iou = target_x,
                                                          coord_weight = target_x;
  std::vector<int64_t> target_class(responsible.size(), 0);
  const auto pred_a = pred.accessor<float, 5>();

  YoloLoss loss;
  double iou_sum = 0.0;
  for (int64_t b = 0; b < n; ++b) {
    // Ignore: anchors whose prediction already overlaps a box well.
    for (const auto& box_px : boxes[b]) {
      const std::array<double, 4> box = {box_px[0] / stride, box_px[1] / stride, box_px[2] / stride,
                                         box_px[3] / stride};
      for (int64_t a = 0; a < anchors; ++a)
        for (int64_t j = 0; j < grid_h; ++j)
          for (int64_t i = 0; i < grid_w; ++i) {
            const std::array<double, 4> p = {pred_a[b][a][j][i][0], pred_a[b][a][j][i][1], pred_a[b][a][j][i][2],
                                             pred_a[b][a][j][i][3]};
            if (tracker::box_iou(p, box) > options.ignore_iou)
              noobject[((b * anchors + a) * grid_h + j) * grid_w + i] = 0.0f;
          }
    }
    for (const auto& box_px : boxes[b]) {
      const double bw = (box_px[2] - box_px[0]) / stride, bh = (box_px[3] - box_px[1]) / stride;
      const double bx = (box_px[0] + box_px[2]) / 2 / stride, by = (box_px[1] + box_px[3]) / 2 / stride;
      if (!(bw > 0 && bh > 0)) continue;
      const int64_t i = std::clamp<int64_t>(static_cast<int64_t>(std::floor(bx)), 0, grid_w - 1);
      const int64_t j = std::clamp<int64_t>(static_cast<int64_t>(std::floor(by)), 0, grid_h - 1);
      int64_t best = 0;
      double best_iou = -1.0;
      for (int64_t a = 0; a < anchors; ++a) {
        const double iou = centred_iou(bw, bh, spec.anchors[a].width_cells, spec.anchors[a].height_cells);
        if (iou > best_iou) best_iou = iou, best = a;
      }
      const int64_t at = ((b * anchors + best) * grid_h + j) * grid_w + i;
      responsible[at] = 1.0f;
      noobject[at] = 0.0f;
      target_x[at] = static_cast<float>(bx - i);
      target_y[at] = static_cast<float>(by - j);
      target_w[at] = static_cast<float>(std::log(bw / spec.anchors[best].width_cells));
      target_h[at] = static_cast<float>(std::log(bh / spec.anchors[best].height_cells));
      coord_weight[at] = static_cast<float>(2.0 - (bw / grid_w) * (bh / grid_h));
      const std::array<double, 4> p = {pred_a[b][best][j][i][0], pred_a[b][best][j][i][1],
                                       pred_a[b][best][j][i][2], pred_a[b][best][j][i][3]};
      const double iou = tracker::box_iou(p, {bx - bw / 2, by - bh / 2, bx + bw / 2, by + bh / 2});
      target_iou[at] = static_cast<float>(iou);
      target_class[at] = 0;  // one class: marker
      iou_sum += iou;
      ++loss.boxes;
    }
  }
  auto tensor = [&](const std::vector<float>& v) { return torch::from_blob(const_cast<float*>(v.data()), shape).clone(); };
  const torch::Tensor resp = tensor(responsible), noobj = tensor(noobject);

  const torch::Tensor coord = options.coord_scale * (resp * tensor(coord_weight) *
                                                     ((x - tensor(target_x)).pow(2) + (y - tensor(target_y)).pow(2) +
                                                      (w - tensor(target_w)).pow(2) + (h - tensor(target_h)).pow(2)))
                                                        .sum();
  torch::Tensor object, no_object;
  if (options.objectness_bce) {
    const torch::Tensor logit = out.select(2, 4);
    object = options.object_scale *
             (resp * torch::binary_cross_entropy_with_logits(logit, tensor(target_iou), {}, {}, at::Reduction::None)).sum();
    no_object = options.noobject_scale *
                (noobj * torch::binary_cross_entropy_with_logits(logit, torch::zeros_like(logit), {}, {},
                                                                 at::Reduction::None))
                    .sum();
  } else {
    object = options.object_scale * (resp * (objectness - tensor(target_iou)).pow(2)).sum();
    no_object = options.noobject_scale * (noobj * objectness.pow(2)).sum();
  }
  torch::Tensor classes = torch::zeros({}, output.options());
  if (spec.classes > 1) {
    const torch::Tensor probabilities = torch::softmax(out.narrow(2, 5, spec.classes), 2);
    const torch::Tensor one_hot =
        torch::one_hot(torch::from_blob(target_class.data(), shape, torch::kInt64).clone(), spec.classes)
            .permute({0, 1, 4, 2, 3})
            .to(torch::kFloat32);
    classes = options.class_scale * (resp.unsqueeze(2) * (probabilities - one_hot).pow(2)).sum();
  }
  torch::Tensor prior = torch::zeros({}, output.options());
  if (images_seen < options.prior_images) {
    const torch::Tensor others = 1.0 - resp;
    prior = options.prior_scale *
            (others * ((x - 0.5).pow(2) + (y - 0.5).pow(2) + w.pow(2) + h.pow(2))).sum();
  }
  loss.total = (coord + object + no_object + classes + prior) / static_cast<double>(n);
  loss.coord = coord.item<double>() / n;
  loss.object = object.item<double>() / n;
  loss.noobject = no_object.item<double>() / n;
  loss.classes = classes.item<double>() / n;
  loss.prior = prior.item<double>() / n;
  loss.mean_responsible_iou = loss.boxes ? iou_sum / loss.boxes : 0.0;
  return loss;
}

}  // namespace ldy::training
