#include "tracker/ring_proposals.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <opencv2/imgproc.hpp>

namespace ldy::tracker {

namespace {

// Odd box side whose area equals a disc of radius r (side = r sqrt(pi)).
int box_side(double radius) { return std::max(1, 2 * static_cast<int>(std::lround(radius * 0.8862)) + 1); }

}  // namespace

std::vector<RingProposal> ring_proposals(const cv::Mat& gray, const RingProposalOptions& options) {
  CV_Assert(gray.type() == CV_8UC1);
  cv::Mat image;
  gray.convertTo(image, CV_32F);
  std::map<int, cv::Mat> box_means;  // by side: each side filtered once
  auto mean_of = [&](int side) -> const cv::Mat& {
    auto it = box_means.find(side);
    if (it == box_means.end()) {
      cv::Mat m;
      cv::boxFilter(image, m, CV_32F, cv::Size(side, side), cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
      it = box_means.emplace(side, m).first;
    }
    return it->second;
  };
  // Per pixel, the best scale's contrast: the annulus between the core's box
  // (the ring and the centre, r < 0.28 W) and the outer disc's (r < 0.49 W)
  // minus the core.
  cv::Mat best(image.size(), CV_32F, cv::Scalar(0)), best_width(image.size(), CV_32F, cv::Scalar(0));
  for (double w : options.widths_px) {
    const int inner = box_side(0.28 * w), outer = std::max(box_side(0.49 * w), inner + 2);
    const cv::Mat& core = mean_of(inner);
    const cv::Mat& disc = mean_of(outer);
    const float a_in = float(inner * inner), a_out = float(outer * outer);
    for (int y = 0; y < image.rows; ++y) {
      const float* c = core.ptr<float>(y);
      const float* d = disc.ptr<float>(y);
      float* b = best.ptr<float>(y);
      float* bw = best_width.ptr<float>(y);
      for (int x = 0; x < image.cols; ++x) {
        const float annulus = (a_out * d[x] - a_in * c[x]) / (a_out - a_in);
        const float contrast = annulus - c[x];
        if (contrast > b[x]) b[x] = contrast, bw[x] = float(w);
      }
    }
  }
  // Local maxima above the threshold, strongest first; one per neighbourhood
  // of the responding scale.
  cv::Mat dilated;
  cv::dilate(best, dilated, cv::Mat::ones(5, 5, CV_8U));
  std::vector<RingProposal> peaks;
  for (int y = 0; y < best.rows; ++y) {
    const float* b = best.ptr<float>(y);
    const float* d = dilated.ptr<float>(y);
    const float* bw = best_width.ptr<float>(y);
    for (int x = 0; x < best.cols; ++x)
      if (b[x] >= options.min_contrast && b[x] >= d[x]) peaks.push_back({{double(x), double(y)}, bw[x], b[x]});
  }
  std::sort(peaks.begin(), peaks.end(), [](const RingProposal& a, const RingProposal& b) {
    if (a.score != b.score) return a.score > b.score;
    return std::tie(a.center_px[1], a.center_px[0]) < std::tie(b.center_px[1], b.center_px[0]);
  });
  std::vector<RingProposal> kept;
  for (const RingProposal& p : peaks) {
    bool near = false;
    for (const RingProposal& k : kept)
      if (std::hypot(p.center_px[0] - k.center_px[0], p.center_px[1] - k.center_px[1]) <
          0.5 * std::max(p.width_px, k.width_px) + 2.0) {
        near = true;
        break;
      }
    if (near) continue;
    kept.push_back(p);
    if (int(kept.size()) >= options.max_proposals) break;
  }
  return kept;
}

}  // namespace ldy::tracker
