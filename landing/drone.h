// The simulated drone of the closed-loop landing: a multicopter whose
// velocity loop follows velocity commands through a first-order lag, within
// limits on speed, acceleration and tilt, pushed by the scene's wind (mean
// and Dryden gusts, render/wind.h) through linear drag; the airframe tilts
// toward its thrust, and the gimbal removes most of that tilt from the camera.
// Its navigation sensors (height, velocity, compass) have seeded errors.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "render/camera.h"
#include "render/scene_description.h"
#include "render/wind.h"

namespace ldy::landing {

// Limits and responses: a DJI Phantom 4 class airframe in its positioning mode.
struct DroneLimits {
  double max_horizontal_speed_mps = 6.0;
  double max_climb_mps = 3.0;
  double max_descent_mps = 4.0;
  double max_tilt_deg = 25.0;          // the thrust's tilt from vertical
  double max_vertical_accel_mps2 = 4.0;
  double max_yaw_rate_dps = 90.0;
  double velocity_lag_s = 0.5;         // horizontal velocity loop, first order
  double vertical_lag_s = 0.4;         // vertical velocity loop
  double yaw_lag_s = 0.3;              // yaw rate loop
  double drag_time_s = 4.0;            // the air accelerates the drone by (wind - velocity) / drag_time
  // The flight controller's estimate of the wind (its velocity loop's
  // integrator) follows the true wind with this lag: slower gusts are
  // cancelled, faster ones push the drone.
  double wind_estimate_lag_s = 2.0;
  double camera_height_on_ground_m = 0.2;  // the camera's height when the legs touch
};

struct DroneState {
  double time_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // world, z up; the camera's centre
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;             // CCW from above; 0: the image's up is world +y
  double yaw_rate_dps = 0.0;
  Eigen::Vector2d thrust_mps2 = Eigen::Vector2d::Zero();  // horizontal thrust acceleration (the tilt)
  bool on_ground = false;
  double tilt_deg() const;          // the airframe's tilt from vertical
};

struct VelocityCommand {
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // world frame
  double yaw_rate_dps = 0.0;
};

class DroneSimulator {
 public:
  static constexpr double kStep = render::DrydenGusts::kStep;  // 10 ms, the gusts' sample time

  // `gimbal_pitch_deg` / `gimbal_roll_deg`: the gimbal's fixed residual error.
  DroneSimulator(const DroneLimits& limits, const render::WindSpec& wind, uint64_t seed, const DroneState& start,
                 double gimbal_pitch_deg = 0.0, double gimbal_roll_deg = 0.0);

  void set_command(const VelocityCommand& command) { command_ = command; }
  // One step of kStep. On the ground the drone stays where it touched down.
  void step();
  const DroneState& state() const { return state_; }

  // The camera's pose for a drone state: the gimbal looks down, keeps the
  // yaw, and lets through a share of the airframe's tilt (1 - stabilisation).
  render::CameraPose camera_pose(const DroneState& state) const;
  // The camera's residual tilt in that pose (nadir_world_from_cam's pitch
  // and roll, degrees): the fixed gimbal error plus the share of the tilt.
  Eigen::Vector2d camera_tilt_deg(const DroneState& state) const;

 private:
  DroneLimits limits_;
  render::DrydenGusts gusts_;
  double stabilization_;
  double gimbal_pitch_deg_, gimbal_roll_deg_;
  DroneState state_;
  VelocityCommand command_;
  Eigen::Vector2d wind_ = Eigen::Vector2d::Zero();  // now: mean and gust, world x, y
  Eigen::Vector2d wind_estimate_ = Eigen::Vector2d::Zero();
};

// The drone's own navigation: what the controller knows besides the tracker.
struct NavigationOptions {
  // Height above the ground: a rangefinder below rangefinder_max_m, the
  // barometer above it.
  double rangefinder_max_m = 8.0;
  double rangefinder_noise_m = 0.01;      // plus rangefinder_noise_ratio of the height, RMS
  double rangefinder_noise_ratio = 0.005;
  double baro_noise_m = 0.1;              // white, RMS
  double baro_bias_m = 0.5;               // slow bias, RMS (first-order Gauss-Markov)
  double baro_bias_time_s = 30.0;
  double velocity_noise_mps = 0.05;       // velocity estimate (GNSS / optical flow), white RMS per axis
  double velocity_bias_mps = 0.02;        // slow bias, RMS per axis
  double velocity_bias_time_s = 20.0;
  double compass_bias_deg = 2.0;          // constant per run, RMS
  double gimbal_angle_noise_deg = 0.1;    // the gimbal's attitude report (pitch, roll), white RMS
};

struct NavigationReading {
  double height_m = 0.0;                  // measured camera height above the ground
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // estimated, world
  double yaw_deg = 0.0;                   // compass
  double camera_pitch_deg = 0.0;          // the gimbal's report of the camera's residual tilt
  double camera_roll_deg = 0.0;
};

// Seeded sensor errors: the reading at step k depends only on the seed and
// the truth, so a run is deterministic.
class NavigationSensors {
 public:
  NavigationSensors(const NavigationOptions& options, uint64_t seed);
  // Called once per simulator step, in order; `camera_tilt_deg` is the
  // camera's true residual pitch and roll (DroneSimulator::camera_tilt_deg).
  NavigationReading read(const DroneState& truth, const Eigen::Vector2d& camera_tilt_deg);

 private:
  NavigationOptions options_;
  uint64_t seed_;
  uint32_t step_ = 0;
  double baro_bias_ = 0.0, compass_bias_ = 0.0;
  Eigen::Vector3d velocity_bias_ = Eigen::Vector3d::Zero();
  std::array<double, 4> normals(uint32_t channel);
};

}  // namespace ldy::landing
