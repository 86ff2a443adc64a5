// A cheap native-resolution first stage for acquisition: where in the full
// frame might the marker be? The marker's outer white disc (r < 0.49 W)
// around its black ring (0.10-0.28 W) stays a bright annulus around a dark
// core down to a few pixels across, which box sums over one integral image
// find at every scale in milliseconds for the whole 1280 x 720 frame, where
// the network would need over a second at native resolution. The network then
// verifies the best few proposals on native-resolution crops
// (tracker/marker_tracker.h).
#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>

namespace ldy::tracker {

struct RingProposalOptions {
  // Marker widths searched, px: 6 px is the sheet at about 115 m, 27 px at
  // about 25 m; closer markers are the full frame's (docs/tracker.md).
  std::vector<double> widths_px = {6, 8, 11, 15, 20, 27};
  // Annulus mean minus core mean, gray levels (0-255). A 14 px marker in the
  // evening fog at 50 m shows 8-12; the wedge evidence (tracker/marker_tracker.h)
  // keeps the look-alikes this lets through from being shown.
  double min_contrast = 5.0;
  int max_proposals = 24;
};

struct RingProposal {
  std::array<double, 2> center_px;  // OpenCV pixel centres
  // The scale that responded best. A smaller scale can fit a part of a large
  // marker (its dark ring against the white centre) as well as the whole, so
  // this can be below the marker's width, never far above it.
  double width_px = 0.0;
  double score = 0.0;  // contrast, gray levels
};

// Keeps its frame-sized buffers from call to call: a fresh allocation per
// frame costs more in page faults than the search itself.
class RingProposer {
 public:
  explicit RingProposer(RingProposalOptions options = {}) : options_(std::move(options)) {}
  // `gray` is 8-bit (the mean of R, G and B). Proposals are sorted by score,
  // best first, at most one per neighbourhood of its own size.
  std::vector<RingProposal> find(const cv::Mat& gray);

 private:
  RingProposalOptions options_;
  cv::Mat integral_, best_, best_width_, dilated_;
};

}  // namespace ldy::tracker
