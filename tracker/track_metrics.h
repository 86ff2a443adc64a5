// The tracker's figures against ground truth, frame by frame: what
// `ldy track` prints and the tracker tests assert. (ldy eval reports the
// paper's full set.)
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "annotations/frame_record.h"

namespace ldy::tracker {

struct TrackSummary {
  int frames = 0;
  int marker_frames = 0;       // frames whose marker is visible (a ground-truth box)
  int found = 0;               // of those, output box with IoU >= 0.5
  int false_outputs = 0;       // an output box on a frame without a visible marker
  int skipped = 0;             // real-time mode: frames the tracker had no time for (each a miss)
  std::vector<double> center_errors_px;     // frames with both centres, visible marker
  std::vector<double> direction_errors_deg; // frames with both directions
  int direction_asked = 0;     // frames with a ground-truth direction and an output centre
  double total_ms = 0.0;

  double recall() const { return marker_frames ? static_cast<double>(found) / marker_frames : 0.0; }
  double mean_center_error_px() const;
  double median_center_error_px() const;
  double mean_direction_error_deg() const;
  double median_direction_error_deg() const;
  double direction_known_share() const {
    return direction_asked ? static_cast<double>(direction_errors_deg.size()) / direction_asked : 0.0;
  }
  // Frames the tracker processed per second of its own time.
  double fps() const { return total_ms > 0 ? 1000.0 * (frames - skipped) / total_ms : 0.0; }
};

double wrapped_angle_difference_deg(double a, double b);

// Adds one frame: `truth` its ground truth, the rest the tracker's output.
void accumulate(TrackSummary& summary, const annotations::FrameRecord& truth,
                const std::optional<std::array<double, 2>>& center_px, const std::optional<double>& direction_deg,
                const std::optional<std::array<double, 4>>& bbox_px, double frame_ms);

}  // namespace ldy::tracker
