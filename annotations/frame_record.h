// The per-frame record shared by the renderer's ground truth and, later, the
// tracker's output. Field names are defined here once; docs/ground_truth.md
// documents them. One reader serves both producers.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ldy::annotations {

// Pixel coordinates follow OpenCV: the centre of the top-left pixel is (0, 0),
// x grows to the right, y grows downwards. A W x H image spans
// [-0.5, W - 0.5] x [-0.5, H - 0.5].
struct FrameRecord {
  std::string image;                            // file name relative to the record file
  int frame = 0;                                // index within the sequence
  double time_s = 0.0;                          // middle of the exposure
  std::optional<std::array<double, 2>> center_px;  // marker centre, sub-pixel
  std::optional<double> direction_deg;          // image-plane angle, CCW from +x as displayed
  std::optional<std::array<double, 4>> bbox_px;    // [xmin, ymin, xmax, ymax], clipped to the image
  double visible_fraction = 0.0;                // sheet area in view and unoccluded, 0..1

  // Ground truth only (absent in tracker output).
  std::optional<std::array<double, 4>> bbox_unclipped_px;  // tight box before clipping
  std::optional<double> marker_width_px;        // projected sheet width along its own x axis
  std::optional<double> altitude_m;             // camera height above the marker plane
  std::optional<std::array<double, 12>> cam_from_world;  // 3x4, row-major [R | t]
  std::optional<std::array<double, 4>> intrinsics;       // fx, fy, cx, cy
  std::optional<double> sun_elevation_deg;
  std::optional<double> sun_azimuth_deg;        // clockwise from north
  std::optional<int> image_width;
  std::optional<int> image_height;

  // Datasets (ldy generate): the sequence the frame belongs to, and the
  // conditions it was rendered under (docs/datasets.md), as a JSON object.
  std::optional<std::string> sequence;
  nlohmann::json conditions;  // null when absent
};

nlohmann::json to_json(const FrameRecord& record);

// One line of a tracker's output (`ldy track`; docs/tracker.md): the frame
// fields above that a tracker knows, and what it did on the frame. ldy eval
// reads these lines as FrameRecords (plus timing_ms and method).
struct TrackRecord {
  std::string image;
  int frame = 0;
  double time_s = 0.0;
  std::optional<std::string> sequence;             // datasets only
  std::optional<std::array<double, 2>> center_px;
  std::optional<double> direction_deg;
  double direction_confidence = 0.0;
  std::optional<std::array<double, 4>> bbox_px;
  double confidence = 0.0;
  std::string state;          // detected, predicted, lost, skipped
  std::string method;         // as given to ldy track, "-full" added for --full-frame
  bool full_frame = false;    // the full-frame network ran on this frame
  bool refined = false;       // the centre was measured by the Profile Checker or the pattern fit
  bool direction_measured = false;
  bool direction_gated = false;
  struct Timing {
    double read = 0, preprocess = 0, detect = 0, profile = 0, kalman = 0, track = 0;
    std::optional<double> modelled;  // the cost model's figure (ldy methods, frames not skipped)
  } timing_ms;
};

nlohmann::json to_json(const TrackRecord& record);

// Throws std::runtime_error naming `where` (e.g. "file.jsonl:12") and the field.
FrameRecord from_json(const nlohmann::json& j, const std::string& where);

// Reads a JSON-lines file of records. Blank lines are skipped; a broken line
// or a bad field throws with file:line and the field name.
std::vector<FrameRecord> read_records(const std::string& path);

// Writes all records as JSON lines, atomically (temporary file, then rename).
void write_records(const std::string& path, const std::vector<FrameRecord>& records);

}  // namespace ldy::annotations
