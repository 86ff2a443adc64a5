// The paper's metrics (Nguyen et al. 2018, section 4.2.3, Tables 7-9,
// Figures 13-20) of one method's per-frame output against the ground truth.
//
// Detection, with the paper's rule of one marker per image, at each IoU
// threshold t: an output box with IoU > t on a frame with a marker is a true
// positive; any other output box is a false positive (a box with IoU <= t,
// or a box on a frame without a visible marker); a frame with a marker and
// no true positive is a false negative (no box, or a box with IoU <= t, as in
// VOC). P = TP / (TP + FP), R = TP / (TP + FN) = TP / marker frames.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "annotations/frame_record.h"

namespace ldy::evaluation {

// IoU thresholds 0.1, 0.2, ..., 0.9.
const std::vector<double>& iou_thresholds();

struct Prediction {
  annotations::FrameRecord record;   // image, center_px, direction_deg, bbox_px
  std::optional<double> frame_ms;    // timing_ms.read + timing_ms.track, when given
  std::string method;                // the line's "method", when given
};

// Reads a JSON-lines prediction file (ldy track's output, or anyone's with
// the same field names). A broken line or field throws naming file:line and
// the field; so does an image listed twice.
std::vector<Prediction> read_predictions(const std::string& path);

// Centre and direction by the true marker width, px: [0, 7), [7, 20),
// [20, 40), [40, 80), [80, 150), [150, inf).
struct WidthBand {
  double min_px = 0.0, max_px = 0.0;
  std::vector<double> center_errors_px;      // frames with a visible marker and an output centre
  std::vector<double> direction_errors_deg;  // frames with both directions
  int direction_asked = 0;                   // frames with a true direction and an output centre
  std::string name() const;                  // "7-20", "150+"
  double direction_known_share() const;
  int direction_errors_above(double deg) const;
};
const std::vector<std::pair<double, double>>& width_bands();

struct GroupMetrics {
  int frames = 0;
  int marker_frames = 0;                 // frames whose marker is visible
  std::vector<int> true_positives, false_positives, false_negatives;  // per threshold
  std::vector<double> center_errors_px;  // frames with a visible marker and an output centre
  std::vector<double> center_error_altitudes_m;
  std::vector<double> direction_errors_deg;  // frames with both directions (wrapped)
  int direction_asked = 0;               // frames with a true direction and an output centre
  std::vector<double> frame_ms;          // per frame, when the predictions carry timing
  std::vector<std::pair<double, bool>> found_by_altitude;  // (altitude, IoU > 0.5) per marker frame
  std::vector<WidthBand> bands;          // one per width_bands(), by the truth's marker_width_px

  double precision(size_t threshold) const;
  double recall(size_t threshold) const;
  double direction_unknown_share() const;
  nlohmann::json to_json() const;
};

struct MethodMetrics {
  std::string name;
  std::map<std::string, GroupMetrics> groups;  // "all", "far", "close", and e.g. "morning-far"
  int missing_frames = 0;                      // ground-truth frames without a prediction line
};

// The groups a ground-truth frame belongs to: "all"; its distance (far above
// 10 m, else close: conditions.distance, or the altitude); and its condition
// (conditions.time_of_day + "-" + distance) when the frame has conditions.
std::vector<std::string> groups_of(const annotations::FrameRecord& truth);

// Scores `predictions` against `truth` (matched by `image`). A truth frame
// without a prediction is an error naming it, unless missing_as_miss: then it
// counts as a frame with no output.
MethodMetrics evaluate(const std::string& name, const std::vector<annotations::FrameRecord>& truth,
                       const std::vector<Prediction>& predictions, bool missing_as_miss,
                       const std::string& predictions_path);

// Statistics used by the report.
double mean_of(const std::vector<double>& v);
double stddev_of(const std::vector<double>& v);
double median_of(std::vector<double> v);

}  // namespace ldy::evaluation
