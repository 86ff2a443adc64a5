// One closed-loop landing: each frame is rendered at the simulated drone's
// true pose, the tracker measures it with its latency (the cost model of
// tracker/cost_model.h, or the wall clock), frames it has no time for are
// skipped as in `ldy track --realtime`, and the controller steers on the
// tracker's output and the drone's navigation alone. docs/landing.md.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "annotations/frame_record.h"
#include "landing/controller.h"
#include "landing/drone.h"
#include "render/scene_description.h"
#include "tracker/cost_model.h"
#include "tracker/detector.h"
#include "tracker/marker_tracker.h"

namespace ldy::landing {

// A box put over the marker for a while, once the drone first descends
// through an altitude: the hold-and-reacquire path.
struct CoverEvent {
  double at_altitude_m = 15.0;
  double duration_s = 1.0;
  double side_m = 1.6;     // square, centred on the marker
  double height_m = 0.3;
};

struct LandingOptions {
  DroneLimits drone;
  NavigationOptions navigation;
  ControllerOptions controller;
  tracker::TrackerOptions tracker;
  tracker::TrackerCostTable costs;
  bool wall_clock_latency = false;  // the measured time instead of the cost model (not deterministic)
  double control_rate_hz = 50.0;
  double max_time_s = 120.0;        // then the run ends as timed out
  std::optional<CoverEvent> cover;
  bool render_skipped = false;      // render frames the tracker skips too (for a video)
};

// One camera frame of a run.
struct LandingFrame {
  int frame = 0;
  double time_s = 0.0;                 // the middle of its exposure
  DroneState truth;                    // at time_s
  double measured_height_m = 0.0;
  VelocityCommand command;             // in force at time_s
  Stage stage = Stage::kAcquire;
  bool taken = false;                  // false: skipped by the tracker (busy)
  std::optional<tracker::TrackResult> track;
  double latency_ms = 0.0;             // the tracker's cost for this frame (taken frames)
  std::optional<annotations::FrameRecord> truth_record;  // the marker in the image (taken frames)
  bool covered = false;
  std::optional<Eigen::Vector2d> estimated_offset_m;      // the controller's marker offset
};

enum class Outcome { kLanded, kGaveUp, kTimedOut };
const char* to_string(Outcome outcome);

struct LandingSummary {
  Outcome outcome = Outcome::kTimedOut;
  double time_s = 0.0;                 // simulated time at the end (touchdown when landed)
  Eigen::Vector2d touchdown_offset_m = Eigen::Vector2d::Zero();  // camera - marker centre, world
  double touchdown_error_m = 0.0;
  std::optional<double> heading_error_deg;  // the wedge's image angle - 90 at touchdown
  double touchdown_speed_mps = 0.0;    // vertical
  int lost_events = 0;
  double max_tilt_deg = 0.0;
  int frames = 0, frames_taken = 0, frames_skipped = 0, frames_detected = 0;
  double start_altitude_m = 0.0;
  Eigen::Vector2d start_offset_m = Eigen::Vector2d::Zero();
  double wind_mean_mps = 0.0;
  double wall_s = 0.0;
};

// Called for every frame; `bgr` is the rendered frame where one was rendered
// (taken frames, and skipped ones with render_skipped), else null.
using FrameCallback = std::function<void(const LandingFrame& frame, const cv::Mat* bgr)>;

// Flies one landing from the scene's start: trajectory.start_altitude_m,
// offset_start_m and yaw_deg, its wind, light and everything else; the
// scene's seed drives the gusts and the sensors.
LandingSummary fly_landing(const render::SceneDescription& scene, tracker::Detector& detector,
                           const LandingOptions& options, const FrameCallback& on_frame = {});

}  // namespace ldy::landing
