// The paper's metrics (Nguyen et al. 2018, section 4.2.3, Tables 7-9,
// Figures 13-20) of one method's per-frame output against the ground truth.
//
// Detection, with the paper's rule of one marker per image, at each IoU
// threshold t: an output box with IoU >= t on a frame with a marker is a true
// positive (the VOC devkit's and COCO's rule); any other output box is a
// false positive (a box with IoU < t, or a box on a frame without a visible
// marker); a frame with a marker and no true positive is a false negative
// (no box, or a box with IoU < t). P = TP / (TP + FP), R = TP / (TP + FN) =
// TP / marker frames. `ldy eval`, `ldy track`'s summary and `ldy stress`
// all score frames here.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "annotations/frame_record.h"

namespace ldy::evaluation {

// IoU thresholds 0.1, 0.2, ..., 0.9.
const std::vector<double>& iou_thresholds();
// The index of `iou` in iou_thresholds(); throws std::invalid_argument if it is not one.
size_t threshold_index(double iou);
// The one rule for a true positive at an IoU threshold: iou >= threshold.
bool is_match(double iou, double threshold);

// The smallest difference between two directions, degrees in [0, 180].
double wrapped_angle_difference_deg(double a, double b);

// One method's output on one frame, as scored.
struct FrameOutput {
  std::optional<std::array<double, 2>> center_px;
  std::optional<double> direction_deg;
  std::optional<std::array<double, 4>> bbox_px;
};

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
  GroupMetrics();                        // counts sized for iou_thresholds(), bands for width_bands()
  int frames = 0;
  int marker_frames = 0;                 // frames whose marker is visible
  int outputs_without_marker = 0;        // output boxes on frames without a visible marker
  std::vector<int> true_positives, false_positives, false_negatives;  // per threshold
  std::vector<double> center_errors_px;  // frames with a visible marker and an output centre
  std::vector<double> center_error_altitudes_m;
  std::vector<double> direction_errors_deg;  // frames with both directions (wrapped)
  int direction_asked = 0;               // frames with a true direction and an output centre
  std::vector<double> frame_ms;          // per frame, when the predictions carry timing
  std::vector<std::pair<double, bool>> found_by_altitude;  // (altitude, matched at IoU 0.5) per marker frame
  std::vector<WidthBand> bands;          // one per width_bands(), by the truth's marker_width_px

  // Scores one frame: `output` null when the method gave no line for it.
  void add(const annotations::FrameRecord& truth, const FrameOutput* output, std::optional<double> frame_ms);
  // Adds another group's frames, as if they had been added here.
  void merge(const GroupMetrics& other);

  double precision(size_t threshold) const;  // by index in iou_thresholds()
  double recall(size_t threshold) const;
  double precision_at(double iou) const { return precision(threshold_index(iou)); }
  double recall_at(double iou) const { return recall(threshold_index(iou)); }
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

// What `ldy track` prints and the tracker tests assert: every frame of a
// run, those with ground truth scored by GroupMetrics.
struct TrackSummary {
  GroupMetrics scored;         // the frames with ground truth
  int frames = 0;              // every frame, with ground truth or not
  int skipped = 0;             // real-time mode: frames the tracker had no time for (each a miss)
  double total_ms = 0.0;       // the tracker's time over all frames

  // One frame: `truth` null for a frame without ground truth.
  void add(const annotations::FrameRecord* truth, const FrameOutput& output, double frame_ms, bool was_skipped);
  // Another run's frames pooled with these.
  void merge(const TrackSummary& other);

  int marker_frames() const { return scored.marker_frames; }
  int false_outputs() const { return scored.outputs_without_marker; }
  int found() const { return scored.true_positives[threshold_index(0.5)]; }  // marker frames matched at IoU 0.5
  double recall() const;                        // at IoU 0.5; 0 without marker frames
  const std::vector<double>& center_errors_px() const { return scored.center_errors_px; }
  const std::vector<double>& direction_errors_deg() const { return scored.direction_errors_deg; }
  double mean_center_error_px() const;
  double median_center_error_px() const;
  double mean_direction_error_deg() const;
  double median_direction_error_deg() const;
  double direction_known_share() const;         // 0 when no frame asked
  // Frames the tracker processed per second of its own time.
  double fps() const { return total_ms > 0 ? 1000.0 * (frames - skipped) / total_ms : 0.0; }
};

// Statistics used by the report.
double mean_of(const std::vector<double>& v);
double stddev_of(const std::vector<double>& v);
double median_of(std::vector<double> v);

}  // namespace ldy::evaluation
