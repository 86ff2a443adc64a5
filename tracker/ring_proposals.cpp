#include "tracker/ring_proposals.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <opencv2/imgproc.hpp>

namespace ldy::tracker {

namespace {

// Half the odd box side whose area equals a disc of radius r (side = r sqrt(pi)).
int box_half(double radius) { return std::max(0, static_cast<int>(std::lround(radius * 0.8862))); }

}  // namespace

std::vector<RingProposal> RingProposer::find(const cv::Mat& gray) {
  CV_Assert(gray.type() == CV_8UC1);
  cv::integral(gray, integral_, CV_32S);
  best_.create(gray.size(), CV_32F);
  best_width_.create(gray.size(), CV_32F);
  best_.setTo(0);
  best_width_.setTo(0);
  // Per pixel, the best scale's contrast: the mean of the annulus between the
  // core's box (the ring and the centre, r < 0.28 W) and the outer disc's
  // (r < 0.49 W), minus the core's mean.
  for (double w : options_.widths_px) {
    const int hi = box_half(0.28 * w), ho = std::max(box_half(0.49 * w), hi + 1);
    const float a_in = float((2 * hi + 1) * (2 * hi + 1)), a_out = float((2 * ho + 1) * (2 * ho + 1));
    const float inv_in = 1.0f / a_in, inv_annulus = 1.0f / (a_out - a_in);
    for (int y = ho; y < gray.rows - ho; ++y) {
      // Box [x - h, x + h] x [y - h, y + h]: integral rows y - h and y + h + 1.
      const int* in_top = integral_.ptr<int>(y - hi);
      const int* in_bottom = integral_.ptr<int>(y + hi + 1);
      const int* out_top = integral_.ptr<int>(y - ho);
      const int* out_bottom = integral_.ptr<int>(y + ho + 1);
      float* b = best_.ptr<float>(y);
      float* bw = best_width_.ptr<float>(y);
      const float wf = float(w);
      for (int x = ho; x < gray.cols - ho; ++x) {
        const int s_in = in_bottom[x + hi + 1] - in_bottom[x - hi] - in_top[x + hi + 1] + in_top[x - hi];
        const int s_out = out_bottom[x + ho + 1] - out_bottom[x - ho] - out_top[x + ho + 1] + out_top[x - ho];
        const float core = float(s_in) * inv_in;
        const float contrast = float(s_out - s_in) * inv_annulus - core;
        const bool better = contrast > b[x];  // branch-free, so the loop vectorises
        b[x] = better ? contrast : b[x];
        bw[x] = better ? wf : bw[x];
      }
    }
  }
  // Local maxima above the threshold, strongest first; one per neighbourhood
  // of the responding scale.
  cv::dilate(best_, dilated_, cv::Mat::ones(5, 5, CV_8U));
  std::vector<RingProposal> peaks;
  for (int y = 0; y < best_.rows; ++y) {
    const float* b = best_.ptr<float>(y);
    const float* d = dilated_.ptr<float>(y);
    const float* bw = best_width_.ptr<float>(y);
    for (int x = 0; x < best_.cols; ++x)
      if (b[x] >= options_.min_contrast && b[x] >= d[x]) peaks.push_back({{double(x), double(y)}, bw[x], b[x]});
  }
  std::sort(peaks.begin(), peaks.end(), [](const RingProposal& a, const RingProposal& b) {
    if (a.score != b.score) return a.score > b.score;
    return std::tie(a.center_px[1], a.center_px[0]) < std::tie(b.center_px[1], b.center_px[0]);
  });
  std::vector<RingProposal> kept;
  for (const RingProposal& p : peaks) {
    const bool near = std::any_of(kept.begin(), kept.end(), [&](const RingProposal& k) {
      return std::hypot(p.center_px[0] - k.center_px[0], p.center_px[1] - k.center_px[1]) <
             0.5 * std::max(p.width_px, k.width_px) + 2.0;
    });
    if (near) continue;
    kept.push_back(p);
    if (int(kept.size()) >= options_.max_proposals) break;
  }
  return kept;
}

}  // namespace ldy::tracker
