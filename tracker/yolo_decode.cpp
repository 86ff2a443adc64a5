#include "tracker/yolo_decode.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ldy::tracker {

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

double box_iou(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const double iw = std::min(a[2], b[2]) - std::max(a[0], b[0]);
  const double ih = std::min(a[3], b[3]) - std::max(a[1], b[1]);
  if (iw <= 0.0 || ih <= 0.0) return 0.0;
  const double inter = iw * ih;
  const double area_a = (a[2] - a[0]) * (a[3] - a[1]);
  const double area_b = (b[2] - b[0]) * (b[3] - b[1]);
  const double uni = area_a + area_b - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

std::vector<Detection> decode_yolo(const float* output, int grid_h, int grid_w, const NetworkSpec& spec,
                                   double min_confidence) {
  const int fields = spec.outputs_per_anchor();
  const size_t plane = static_cast<size_t>(grid_h) * grid_w;
  const double stride = NetworkSpec::kStride;
  std::vector<Detection> detections;
  for (size_t a = 0; a < spec.anchors.size(); ++a) {
    const float* base = output + a * fields * plane;
    for (int y = 0; y < grid_h; ++y) {
      for (int x = 0; x < grid_w; ++x) {
        const size_t at = static_cast<size_t>(y) * grid_w + x;
        const double objectness = sigmoid(base[4 * plane + at]);
        // Softmax over the classes; the best class's probability.
        double best_logit = base[5 * plane + at];
        for (int c = 1; c < spec.classes; ++c) best_logit = std::max<double>(best_logit, base[(5 + c) * plane + at]);
        double sum = 0.0;
        for (int c = 0; c < spec.classes; ++c) sum += std::exp(base[(5 + c) * plane + at] - best_logit);
        const double confidence = objectness / sum;
        if (!(confidence > min_confidence)) continue;
        const double cx = (sigmoid(base[0 * plane + at]) + x) * stride;
        const double cy = (sigmoid(base[1 * plane + at]) + y) * stride;
        const double w = spec.anchors[a].width_cells * std::exp(std::min<double>(base[2 * plane + at], 20.0)) * stride;
        const double h = spec.anchors[a].height_cells * std::exp(std::min<double>(base[3 * plane + at], 20.0)) * stride;
        Detection d;
        d.box = {cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2};
        d.confidence = confidence;
        d.anchor = static_cast<int>(a);
        d.cell_x = x;
        d.cell_y = y;
        detections.push_back(d);
      }
    }
  }
  std::stable_sort(detections.begin(), detections.end(), [](const Detection& l, const Detection& r) {
    if (l.confidence != r.confidence) return l.confidence > r.confidence;
    if (l.cell_y != r.cell_y) return l.cell_y < r.cell_y;
    if (l.cell_x != r.cell_x) return l.cell_x < r.cell_x;
    return l.anchor < r.anchor;
  });
  return detections;
}

std::vector<Detection> non_max_suppression(const std::vector<Detection>& sorted, double iou_threshold) {
  std::vector<Detection> kept;
  for (const Detection& d : sorted) {
    bool suppressed = false;
    for (const Detection& k : kept)
      if (box_iou(d.box, k.box) > iou_threshold) {
        suppressed = true;
        break;
      }
    if (!suppressed) kept.push_back(d);
  }
  return kept;
}

namespace {

double shape_iou(const Anchor& a, const Anchor& b) {
  const double inter = std::min(a.width_cells, b.width_cells) * std::min(a.height_cells, b.height_cells);
  return inter / (a.width_cells * a.height_cells + b.width_cells * b.height_cells - inter);
}

}  // namespace

std::vector<Anchor> kmeans_anchors(const std::vector<Anchor>& boxes, int count, double* mean_iou) {
  if (count <= 0) throw std::invalid_argument("kmeans_anchors: count must be positive");
  if (boxes.size() < static_cast<size_t>(count))
    throw std::invalid_argument("kmeans_anchors: " + std::to_string(boxes.size()) + " boxes for " +
                                std::to_string(count) + " anchors");
  std::vector<Anchor> sorted = boxes;
  std::sort(sorted.begin(), sorted.end(), [](const Anchor& l, const Anchor& r) {
    const double al = l.width_cells * l.height_cells, ar = r.width_cells * r.height_cells;
    if (al != ar) return al < ar;
    return l.width_cells < r.width_cells;
  });
  std::vector<Anchor> centres(count);
  for (int k = 0; k < count; ++k)
    centres[k] = sorted[static_cast<size_t>((k + 0.5) / count * sorted.size())];
  std::vector<int> assignment(sorted.size(), -1);
  for (int iteration = 0; iteration < 300; ++iteration) {
    bool changed = false;
    for (size_t i = 0; i < sorted.size(); ++i) {
      int best = 0;
      double best_iou = -1.0;
      for (int k = 0; k < count; ++k) {
        const double iou = shape_iou(sorted[i], centres[k]);
        if (iou > best_iou) best_iou = iou, best = k;
      }
      if (assignment[i] != best) assignment[i] = best, changed = true;
    }
    std::vector<double> sum_w(count, 0.0), sum_h(count, 0.0);
    std::vector<int> members(count, 0);
    for (size_t i = 0; i < sorted.size(); ++i) {
      sum_w[assignment[i]] += sorted[i].width_cells;
      sum_h[assignment[i]] += sorted[i].height_cells;
      ++members[assignment[i]];
    }
    for (int k = 0; k < count; ++k)
      if (members[k] > 0) centres[k] = {sum_w[k] / members[k], sum_h[k] / members[k]};
    if (!changed) break;
  }
  std::sort(centres.begin(), centres.end(), [](const Anchor& l, const Anchor& r) {
    return l.width_cells * l.height_cells < r.width_cells * r.height_cells;
  });
  if (mean_iou) {
    double total = 0.0;
    for (const Anchor& box : sorted) {
      double best = 0.0;
      for (const Anchor& c : centres) best = std::max(best, shape_iou(box, c));
      total += best;
    }
    *mean_iou = total / sorted.size();
  }
  return centres;
}

}  // namespace ldy::tracker
