#include "landing/controller.h"

#include <algorithm>
#include <cmath>

#include "render/camera.h"

namespace ldy::landing {

namespace {

constexpr double kDeg = 180.0 / M_PI;

double wrap_deg(double a) { return std::remainder(a, 360.0); }

}  // namespace

const char* to_string(Stage stage) {
  switch (stage) {
    case Stage::kAcquire: return "acquire";
    case Stage::kCentre: return "centre";
    case Stage::kDescend: return "descend";
    case Stage::kAlign: return "align";
    case Stage::kFinal: return "final";
    case Stage::kHold: return "hold";
    case Stage::kClimb: return "climb";
    case Stage::kGaveUp: return "gave_up";
    case Stage::kLanded: return "landed";
  }
  return "acquire";
}

LandingController::LandingController(const ControllerOptions& options, const CameraCalibration& camera)
    : options_(options), camera_(camera) {}

LandingController::Past LandingController::at(double time_s) const {
  if (history_.empty()) return {time_s, odometry_, height_, yaw_, camera_pitch_, camera_roll_};
  if (time_s <= history_.front().time_s) return history_.front();
  for (size_t i = 1; i < history_.size(); ++i)
    if (time_s <= history_[i].time_s) {
      const Past& a = history_[i - 1];
      const Past& b = history_[i];
      const double f = (time_s - a.time_s) / std::max(b.time_s - a.time_s, 1e-9);
      return {time_s,
              a.odometry + (b.odometry - a.odometry) * f,
              a.height_m + (b.height_m - a.height_m) * f,
              a.yaw_deg + wrap_deg(b.yaw_deg - a.yaw_deg) * f,
              a.camera_pitch_deg + (b.camera_pitch_deg - a.camera_pitch_deg) * f,
              a.camera_roll_deg + (b.camera_roll_deg - a.camera_roll_deg) * f};
    }
  return history_.back();
}

void LandingController::measure(const MarkerMeasurement& m) {
  // In the final stage the sheet is larger than the frame: what the tracker
  // reports there (a partial sheet, a prediction) is not trusted.
  if (stage_ == Stage::kFinal || stage_ == Stage::kLanded || stage_ == Stage::kGaveUp) return;
  if (!m.detected) {
    detections_in_a_row_ = 0;
    return;
  }
  // Where the marker was, seen from where the drone was at the exposure:
  // the pixel's ray, turned by the camera's attitude then (compass yaw and
  // the gimbal's tilt), meets the ground at the measured height.
  const Past then = at(m.frame_time_s);
  const Eigen::Vector3d ray =
      render::nadir_world_from_cam(then.yaw_deg, then.camera_pitch_deg, then.camera_roll_deg) *
      Eigen::Vector3d((m.center_px[0] - camera_.cx) / camera_.focal_px, (m.center_px[1] - camera_.cy) / camera_.focal_px, 1.0);
  if (ray.z() > -1e-3) return;  // at or above the horizon: not the ground
  const Eigen::Vector2d seen = then.odometry + ray.head<2>() * (then.height_m / -ray.z());
  if (!marker_) {
    marker_ = seen;
  } else if ((seen - *marker_).norm() > std::max(options_.gate_min_m, options_.gate_ratio * then.height_m)) {
    if (++outliers_ < options_.outliers_to_restart) return;
    marker_ = seen;  // the estimate was wrong (a false lock before): start again
    target_yaw_deg_.reset();
  } else {
    *marker_ += options_.measurement_blend * (seen - *marker_);
  }
  outliers_ = 0;
  ++detections_in_a_row_;
  last_detection_s_ = now_;
  if (m.direction_deg) {
    // The wedge at the image's top (90 deg) is the landing heading: the
    // drone turns by the image angle's excess over 90.
    const double target = wrap_deg(then.yaw_deg + *m.direction_deg - 90.0);
    target_yaw_deg_ = target_yaw_deg_ ? wrap_deg(*target_yaw_deg_ + options_.heading_blend * wrap_deg(target - *target_yaw_deg_))
                                      : target;
  }
}

std::optional<Eigen::Vector2d> LandingController::estimated_offset_m() const {
  if (!marker_) return std::nullopt;
  return Eigen::Vector2d(*marker_ - odometry_);
}

std::optional<double> LandingController::heading_error_deg() const {
  if (!target_yaw_deg_) return std::nullopt;
  return wrap_deg(*target_yaw_deg_ - yaw_);
}

VelocityCommand LandingController::tick(double time_s, const NavigationReading& nav) {
  const double dt = std::max(0.0, time_s - now_);
  // Odometry: the velocity estimate integrated (trapezoid-free: the last reading).
  odometry_ += nav.velocity_mps.head<2>() * dt;
  now_ = time_s;
  height_ = nav.height_m;
  yaw_ = nav.yaw_deg;
  camera_pitch_ = nav.camera_pitch_deg;
  camera_roll_ = nav.camera_roll_deg;
  history_.push_back({time_s, odometry_, height_, yaw_, camera_pitch_, camera_roll_});
  while (history_.size() > 2 && history_.front().time_s < time_s - 3.0) history_.pop_front();

  VelocityCommand command;
  if (stage_ == Stage::kLanded) return command;
  // Hover over the estimate (or where it is, without one).
  auto hold_over_estimate = [&] {
    if (!marker_) return;
    const double gain = height_ < options_.align_altitude_m ? options_.near_position_gain : options_.position_gain;
    Eigen::Vector2d v = gain * (*marker_ - odometry_);
    if (v.norm() > options_.max_speed_mps) v *= options_.max_speed_mps / v.norm();
    command.velocity_mps.head<2>() = v;
  };
  auto turn_to_marker = [&] {
    if (const auto e = heading_error_deg())
      command.yaw_rate_dps = std::clamp(options_.yaw_gain * *e, -options_.max_yaw_rate_dps, options_.max_yaw_rate_dps);
  };
  const double since_detection = time_s - last_detection_s_;
  switch (stage_) {
    case Stage::kAcquire:
      if (detections_in_a_row_ >= options_.acquire_detections) {
        stage_ = Stage::kCentre;
      } else if (since_detection > options_.give_up_after_s) {
        stage_ = Stage::kGaveUp;
      }
      break;
    case Stage::kHold:
    case Stage::kClimb:
      if (since_detection <= options_.lost_after_s && detections_in_a_row_ > 0) {
        stage_ = Stage::kCentre;
      } else if (time_s - lost_since_s_ > options_.give_up_after_s) {
        stage_ = Stage::kGaveUp;
      } else if (time_s - lost_since_s_ > options_.climb_after_s) {
        stage_ = Stage::kClimb;
      }
      break;
    default: break;
  }
  const bool flying_on_track = stage_ == Stage::kCentre || stage_ == Stage::kDescend || stage_ == Stage::kAlign;
  if (flying_on_track && since_detection > options_.lost_after_s) {
    stage_ = Stage::kHold;
    lost_since_s_ = time_s;
    lost_height_m_ = height_;
    ++lost_events_;
  }
  switch (stage_) {
    case Stage::kCentre:
    case Stage::kDescend:
    case Stage::kAlign: {
      hold_over_estimate();
      const double offset = (*marker_ - odometry_).norm();
      const bool inside = offset < options_.cone_min_m + options_.cone_ratio * height_;
      if (!inside) {
        stage_ = Stage::kCentre;
        break;
      }
      double descent = std::clamp(options_.descent_gain * height_, options_.min_descent_mps, options_.max_descent_mps);
      stage_ = Stage::kDescend;
      if (height_ < options_.align_altitude_m && target_yaw_deg_) {
        stage_ = Stage::kAlign;
        turn_to_marker();
        if (std::abs(*heading_error_deg()) > options_.align_tolerance_deg) descent = options_.min_descent_mps;
      }
      if (height_ < options_.commit_altitude_m) stage_ = Stage::kFinal;
      command.velocity_mps.z() = -descent;
      break;
    }
    case Stage::kFinal:
      hold_over_estimate();
      turn_to_marker();
      command.velocity_mps.z() = -options_.final_descent_mps;
      break;
    case Stage::kHold:
      hold_over_estimate();
      break;
    case Stage::kClimb:
      hold_over_estimate();
      if (height_ < lost_height_m_ + options_.max_climb_m) command.velocity_mps.z() = options_.climb_mps;
      break;
    case Stage::kAcquire:
    case Stage::kGaveUp:
    case Stage::kLanded: break;
  }
  return command;
}

}  // namespace ldy::landing
