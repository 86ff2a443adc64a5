// The tracker's latency from what it did on a frame (TrackerWork), not from
// the wall clock: each expensive stage's time, measured on the 2-core Xeon
// that docs/benchmarks.md describes, kept in this one table. The closed-loop
// landing (ldy land) and `ldy track --realtime --latency model` use it, so
// that a real-time run is deterministic: the same frames are skipped on any
// machine, at any load.
#pragma once

#include <utility>
#include <vector>

#include "tracker/marker_tracker.h"

namespace ldy::tracker {

struct TrackerCostTable {
  // Detector (OpenCV DNN forward, decoding and NMS), ms by input side.
  // Between the rows the time is linear in the input's pixel count; beyond
  // the last it is proportional to it.
  std::vector<std::pair<int, double>> detector_ms = {{96, 13.9}, {128, 25.1}, {160, 36.2}, {320, 149.0}};
  // Pattern fit, ms by the box's longer side (linear between the rows,
  // clamped outside them).
  std::vector<std::pair<double, double>> fit_ms = {{14, 0.45}, {20, 0.55}, {40, 1.60},
                                                   {80, 2.20}, {140, 2.66}, {200, 3.13}};
  double ring_search_ms = 6.25;   // ring proposals on a 1280 x 720 frame
  double profile_check_ms = 1.0;  // Profile Checker v2 on a large box
  double wedge_profile_ms = 0.46;  // the wedge evidence on one box (BM_WedgeProfile, 14-20 px)
  double frame_ms = 1.5;          // per frame: gray regions, Kalman, crop copies
};

// Milliseconds for one detector call at an input side.
double detector_cost_ms(const TrackerCostTable& table, int input_side);
// Milliseconds for one frame's work.
double frame_cost_ms(const TrackerCostTable& table, const TrackerWork& work);

}  // namespace ldy::tracker
