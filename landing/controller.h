// The landing controller: it steers the drone on the tracker's output and the
// drone's own navigation (height, velocity, compass) alone, in stages:
//   acquire  hover until the tracker has held the marker for a few frames;
//   centre   fly over the marker, at constant height, until it is inside the cone;
//   descend  descend inside the cone (offset < cone_min + cone_ratio x height),
//            faster when high;
//   align    below align_altitude_m, also turn to the marker's direction (the wedge
//            at the image's top) and descend slowly until turned;
//   final    below commit_altitude_m the marker fills the frame: descend on the
//            last estimate (kept by the velocity estimate) to touchdown, taking
//            no more measurements;
//   hold     no detection for lost_after_s: hover over the last estimate;
//   climb    still none after climb_after_s: climb to see more, up to max_climb_m;
//   gave_up  still none after give_up_after_s: hover, and say so.
// The tracker's measurements arrive late (its latency); each is placed where
// the drone was when the frame was exposed, by the velocity estimate's
// odometry, so latency shifts nothing; the pixel's ray is turned by the
// camera's attitude then (compass yaw, the gimbal's reported tilt).
#pragma once

#include <array>
#include <deque>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "landing/drone.h"

namespace ldy::landing {

// Gains and limits, one place.
struct ControllerOptions {
  double position_gain = 0.8;       // 1/s: horizontal speed per metre of offset
  // Below align_altitude_m: stiffer, against the gusts' push in the last
  // metres (at 0.8 the 7 m/s runs touched down 7 cm off, the error the
  // controller saw but corrected too slowly).
  double near_position_gain = 1.6;
  double max_speed_mps = 5.0;       // horizontal
  double cone_min_m = 0.3;          // descend only while the offset is below this ...
  double cone_ratio = 0.15;         // ... plus this share of the height
  double descent_gain = 0.3;        // 1/s: descent speed per metre of height
  double max_descent_mps = 4.0;
  double min_descent_mps = 0.4;
  double align_altitude_m = 6.0;    // below: turn to the marker's direction
  double yaw_gain = 1.5;            // 1/s: yaw rate per degree of heading error
  double max_yaw_rate_dps = 45.0;
  double align_tolerance_deg = 5.0; // until turned this close, descend at min_descent_mps
  double commit_altitude_m = 1.0;   // below: the final descent on the estimate
  double final_descent_mps = 0.5;
  double measurement_blend = 0.5;   // weight of a new measurement in the marker's position estimate
  double heading_blend = 0.3;       // ... in its heading estimate
  double gate_min_m = 1.0;          // a measurement this far (or gate_ratio x height) from the estimate
  double gate_ratio = 0.25;         // is an outlier; outliers_to_restart in a row restart the estimate
  int outliers_to_restart = 3;
  int acquire_detections = 3;       // detections in a row to leave acquire
  double lost_after_s = 0.5;
  double climb_after_s = 3.0;
  double climb_mps = 1.0;
  double max_climb_m = 10.0;
  double give_up_after_s = 30.0;    // without a detection (from the start, or since lost)
};

enum class Stage { kAcquire, kCentre, kDescend, kAlign, kFinal, kHold, kClimb, kGaveUp, kLanded };
const char* to_string(Stage stage);

// The camera's calibration, as the controller knows it.
struct CameraCalibration {
  double focal_px = 0.0, cx = 0.0, cy = 0.0;
};

// One tracker output, handed to the controller when it is ready.
struct MarkerMeasurement {
  double frame_time_s = 0.0;              // the middle of the frame's exposure
  bool detected = false;                  // the tracker's state was "detected"
  std::array<double, 2> center_px{};
  std::optional<double> direction_deg;    // image angle, CCW from +x (the ground truth's convention)
};

class LandingController {
 public:
  LandingController(const ControllerOptions& options, const CameraCalibration& camera);

  // A tracker output, ready now (at or before the next tick's time).
  void measure(const MarkerMeasurement& m);
  // The control step at time_s with the navigation reading; the command.
  VelocityCommand tick(double time_s, const NavigationReading& nav);
  void touched_down() { stage_ = Stage::kLanded; }

  Stage stage() const { return stage_; }
  int lost_events() const { return lost_events_; }
  // The estimated marker position relative to the drone (world x, y), if any.
  std::optional<Eigen::Vector2d> estimated_offset_m() const;
  std::optional<double> heading_error_deg() const;  // target yaw - yaw, wrapped

 private:
  struct Past {
    double time_s;
    Eigen::Vector2d odometry;
    double height_m, yaw_deg, camera_pitch_deg, camera_roll_deg;
  };
  Past at(double time_s) const;  // interpolated in the recent history

  ControllerOptions options_;
  CameraCalibration camera_;
  Stage stage_ = Stage::kAcquire;
  double now_ = 0.0;
  Eigen::Vector2d odometry_ = Eigen::Vector2d::Zero();  // integrated velocity estimate
  double yaw_ = 0.0, height_ = 0.0, camera_pitch_ = 0.0, camera_roll_ = 0.0;
  std::deque<Past> history_;
  std::optional<Eigen::Vector2d> marker_;  // in the odometry frame
  std::optional<double> target_yaw_deg_;
  int outliers_ = 0, detections_in_a_row_ = 0, lost_events_ = 0;
  double last_detection_s_ = 0.0;  // delivery time of the last detection (0: the start)
  double lost_since_s_ = 0.0, lost_height_m_ = 0.0;
};

}  // namespace ldy::landing
