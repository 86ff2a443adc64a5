#include "landing/landing_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>

#include <opencv2/imgproc.hpp>

#include "render/ground_truth.h"
#include "render/image_io.h"
#include "render/ray_scene.h"
#include "render/renderer.h"
#include "tracker/realtime_clock.h"

namespace ldy::landing {

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::kLanded: return "landed";
    case Outcome::kGaveUp: return "gave_up";
    case Outcome::kTimedOut: return "timed_out";
  }
  return "timed_out";
}

namespace {

// The drone's recent states, for the renderer (poses across an exposure)
// and the per-frame truth; linear between simulator steps.
class StateHistory {
 public:
  void push(const DroneState& s) {
    states_.push_back(s);
    while (states_.size() > 2 && states_.front().time_s < s.time_s - 1.0) states_.pop_front();
  }
  DroneState at(double time_s) const {
    if (time_s <= states_.front().time_s) return states_.front();
    if (time_s >= states_.back().time_s) return states_.back();
    // Steps are uniform: index directly, then settle on the bracket.
    const double step = DroneSimulator::kStep;
    size_t i = std::min(states_.size() - 2, size_t(std::max(0.0, (time_s - states_.front().time_s) / step)));
    while (i > 0 && states_[i].time_s > time_s) --i;
    while (i + 2 < states_.size() && states_[i + 1].time_s < time_s) ++i;
    const DroneState& a = states_[i];
    const DroneState& b = states_[i + 1];
    const double f = (time_s - a.time_s) / std::max(b.time_s - a.time_s, 1e-12);
    DroneState s = a;
    s.time_s = time_s;
    s.position_m = a.position_m + (b.position_m - a.position_m) * f;
    s.velocity_mps = a.velocity_mps + (b.velocity_mps - a.velocity_mps) * f;
    s.yaw_deg = a.yaw_deg + std::remainder(b.yaw_deg - a.yaw_deg, 360.0) * f;
    s.yaw_rate_dps = a.yaw_rate_dps + (b.yaw_rate_dps - a.yaw_rate_dps) * f;
    s.thrust_mps2 = a.thrust_mps2 + (b.thrust_mps2 - a.thrust_mps2) * f;
    s.on_ground = b.on_ground && f >= 1.0;
    return s;
  }

 private:
  std::deque<DroneState> states_;
};

}  // namespace

LandingSummary fly_landing(const render::SceneDescription& scene, tracker::Detector& detector,
                           const LandingOptions& options, const FrameCallback& on_frame) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double fps = scene.trajectory.fps;
  LandingSummary summary;
  summary.start_altitude_m = scene.trajectory.start_altitude_m;
  summary.start_offset_m = scene.trajectory.offset_start_m;
  summary.wind_mean_mps = scene.wind.mean_mps;

  DroneState start;
  start.position_m = {scene.marker.x_m + scene.trajectory.offset_start_m.x(),
                      scene.marker.y_m + scene.trajectory.offset_start_m.y(), scene.trajectory.start_altitude_m};
  start.yaw_deg = scene.trajectory.yaw_deg;
  DroneSimulator drone(options.drone, scene.wind, scene.seed, start, scene.trajectory.gimbal_pitch_deg,
                       scene.trajectory.gimbal_roll_deg);
  NavigationSensors sensors(options.navigation, scene.seed);
  StateHistory history;
  history.push(start);
  const render::CameraPath path = [&](double t) { return drone.camera_pose(history.at(t)); };

  const render::RayScene world(scene);
  const render::FrameRenderer renderer(world, path);
  std::unique_ptr<render::RayScene> covered_world;
  std::unique_ptr<render::FrameRenderer> covered_renderer;
  if (options.cover) {
    render::SceneDescription covered = scene;
    render::BoxObject box;
    box.centre_m = {scene.marker.x_m, scene.marker.y_m};
    box.size_m = {options.cover->side_m, options.cover->side_m, options.cover->height_m};
    covered.boxes.push_back(box);
    covered_world = std::make_unique<render::RayScene>(covered);
    covered_renderer = std::make_unique<render::FrameRenderer>(*covered_world, path);
  }

  tracker::MarkerTracker tracker(detector, options.tracker);
  tracker.prepare(cv::Size(scene.camera.width, scene.camera.height));
  const CameraCalibration calibration{scene.camera.focal_px(), scene.camera.cx(), scene.camera.cy()};
  LandingController controller(options.controller, calibration);
  tracker::RealtimeClock clock;

  struct Pending {
    double ready_s;
    MarkerMeasurement measurement;
  };
  std::deque<Pending> pending;
  NavigationReading nav = sensors.read(start, drone.camera_tilt_deg(start));
  VelocityCommand command;
  const int steps_per_tick = std::max(1, int(std::lround(1.0 / (options.control_rate_hz * DroneSimulator::kStep))));
  long step_index = 0;
  bool landed = false;
  auto advance_to = [&](double t) {
    while (!landed && drone.state().time_s < t - 1e-9) {
      if (step_index % steps_per_tick == 0) {
        const double now = drone.state().time_s;
        while (!pending.empty() && pending.front().ready_s <= now + 1e-9) {
          controller.measure(pending.front().measurement);
          pending.pop_front();
        }
        command = controller.tick(now, nav);
        drone.set_command(command);
      }
      const double vz = drone.state().velocity_mps.z();
      drone.step();
      ++step_index;
      nav = sensors.read(drone.state(), drone.camera_tilt_deg(drone.state()));
      history.push(drone.state());
      summary.max_tilt_deg = std::max(summary.max_tilt_deg, drone.state().tilt_deg());
      if (drone.state().on_ground) {
        landed = true;
        controller.touched_down();
        summary.touchdown_speed_mps = -vz;
      }
    }
  };

  render::LinearImage image;
  std::vector<uint8_t> rgb;
  cv::Mat bgr;
  std::optional<double> cover_start_s;
  auto available_at = [&](int f) {  // a frame is read out at the end of its exposure
    return f / fps + 0.5 * (renderer.exposure(f).shutter_s + scene.exposure.rolling_shutter_s);
  };
  int f = 0;
  double available = available_at(0);
  for (;; ++f) {
    const double t = f / fps;
    advance_to(available);
    if (landed) {
      summary.outcome = Outcome::kLanded;
      break;
    }
    if (controller.stage() == Stage::kGaveUp) {
      summary.outcome = Outcome::kGaveUp;
      break;
    }
    if (t > options.max_time_s) {
      summary.outcome = Outcome::kTimedOut;
      break;
    }
    LandingFrame lf;
    lf.frame = f;
    lf.time_s = t;
    lf.truth = history.at(t);
    lf.measured_height_m = nav.height_m;
    lf.command = command;
    lf.stage = controller.stage();
    lf.estimated_offset_m = controller.estimated_offset_m();
    if (options.cover && !cover_start_s && lf.truth.position_m.z() <= options.cover->at_altitude_m) cover_start_s = t;
    lf.covered = cover_start_s && t < *cover_start_s + options.cover->duration_s;
    const render::FrameRenderer& frame_renderer = lf.covered ? *covered_renderer : renderer;
    const render::RayScene& frame_world = lf.covered ? *covered_world : world;
    const double next_available = available_at(f + 1);
    lf.taken = clock.takes(available, next_available);
    const bool render = lf.taken || options.render_skipped;
    if (render) {
      frame_renderer.render(f, image);
      render::to_srgb8(image, rgb);
      cv::cvtColor(cv::Mat(image.height, image.width, CV_8UC3, rgb.data()), bgr, cv::COLOR_RGB2BGR);
    }
    if (lf.taken) {
      tracker::TrackResult r = tracker.process(bgr, t);
      lf.latency_ms = options.wall_clock_latency ? r.times.total_ms : tracker::frame_cost_ms(options.costs, r.work);
      clock.processed(available, lf.latency_ms / 1000.0);
      MarkerMeasurement m;
      m.frame_time_s = t;
      m.detected = r.state == tracker::TrackState::kDetected && r.center_px;
      if (r.center_px) m.center_px = *r.center_px;
      m.direction_deg = r.direction_deg;
      pending.push_back({clock.busy_until_s(), m});
      lf.truth_record = render::compute_ground_truth(frame_world, frame_renderer, f, "");
      summary.frames_taken++;
      summary.frames_detected += m.detected ? 1 : 0;
      lf.track = std::move(r);
    } else {
      summary.frames_skipped++;
    }
    summary.frames++;
    if (on_frame) on_frame(lf, render ? &bgr : nullptr);
    available = next_available;
  }
  const DroneState& end = drone.state();
  summary.time_s = end.time_s;
  summary.lost_events = controller.lost_events();
  summary.touchdown_offset_m = end.position_m.head<2>() - Eigen::Vector2d(scene.marker.x_m, scene.marker.y_m);
  summary.touchdown_error_m = summary.touchdown_offset_m.norm();
  if (landed) {
    // The wedge's direction in the image at the touchdown pose: 90 deg is
    // the image's top, where the controller turns it.
    const annotations::FrameRecord at_rest = render::compute_ground_truth(world, renderer, f, "");
    if (at_rest.direction_deg) summary.heading_error_deg = std::remainder(*at_rest.direction_deg - 90.0, 360.0);
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace ldy::landing
