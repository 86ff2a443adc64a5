#include "landing/drone.h"

#include <algorithm>
#include <cmath>

#include "render/random.h"

namespace ldy::landing {

namespace {

constexpr double kGravity = 9.81;
constexpr double kDeg = 180.0 / M_PI;

}  // namespace

double DroneState::tilt_deg() const { return std::atan(thrust_mps2.norm() / kGravity) * kDeg; }

DroneSimulator::DroneSimulator(const DroneLimits& limits, const render::WindSpec& wind, uint64_t seed,
                               const DroneState& start, double gimbal_pitch_deg, double gimbal_roll_deg)
    // The gusts' scale length is taken at the middle of a 50 m descent:
    // Dryden's length grows with height, the model here keeps one.
    : limits_(limits), gusts_(wind, seed, 25.0), stabilization_(std::clamp(wind.gimbal_stabilization, 0.0, 1.0)),
      gimbal_pitch_deg_(gimbal_pitch_deg), gimbal_roll_deg_(gimbal_roll_deg), state_(start) {
  // The flight controller has settled on the mean wind before the run starts.
  wind_ = gusts_.mean_mps();
  wind_estimate_ = wind_;
}

void DroneSimulator::step() {
  const double dt = kStep;
  state_.time_s += dt;
  Eigen::Vector2d gust;
  double yaw_gust;
  gusts_.next(gust, yaw_gust);
  wind_ = gusts_.mean_mps() + gust;
  wind_estimate_ += (wind_ - wind_estimate_) * (dt / limits_.wind_estimate_lag_s);
  if (state_.on_ground) return;

  // The velocity loop: the commanded velocity within the limits, reached
  // through a first-order lag; the thrust also cancels the drag of the wind
  // the controller believes in, within the tilt limit.
  Eigen::Vector2d wanted = command_.velocity_mps.head<2>();
  if (wanted.norm() > limits_.max_horizontal_speed_mps) wanted *= limits_.max_horizontal_speed_mps / wanted.norm();
  const Eigen::Vector2d velocity = state_.velocity_mps.head<2>();
  Eigen::Vector2d thrust = (wanted - velocity) / limits_.velocity_lag_s - (wind_estimate_ - velocity) / limits_.drag_time_s;
  const double max_thrust = kGravity * std::tan(limits_.max_tilt_deg / kDeg);
  if (thrust.norm() > max_thrust) thrust *= max_thrust / thrust.norm();
  const Eigen::Vector2d accel = thrust + (wind_ - velocity) / limits_.drag_time_s;
  const double climb = std::clamp(command_.velocity_mps.z(), -limits_.max_descent_mps, limits_.max_climb_mps);
  const double accel_z = std::clamp((climb - state_.velocity_mps.z()) / limits_.vertical_lag_s,
                                    -limits_.max_vertical_accel_mps2, limits_.max_vertical_accel_mps2);
  const double yaw_rate = std::clamp(command_.yaw_rate_dps, -limits_.max_yaw_rate_dps, limits_.max_yaw_rate_dps);
  state_.yaw_rate_dps += (yaw_rate - state_.yaw_rate_dps) * (dt / limits_.yaw_lag_s);

  // Semi-implicit Euler.
  state_.velocity_mps += Eigen::Vector3d(accel.x(), accel.y(), accel_z) * dt;
  state_.position_m += state_.velocity_mps * dt;
  state_.yaw_deg = std::remainder(state_.yaw_deg + state_.yaw_rate_dps * dt, 360.0);
  state_.thrust_mps2 = thrust;
  if (state_.position_m.z() <= limits_.camera_height_on_ground_m) {
    state_.position_m.z() = limits_.camera_height_on_ground_m;
    state_.on_ground = true;
  }
}

Eigen::Vector2d DroneSimulator::camera_tilt_deg(const DroneState& state) const {
  const double yaw = state.yaw_deg / kDeg;
  const Eigen::Vector2d right(std::cos(yaw), std::sin(yaw)), up(-std::sin(yaw), std::cos(yaw));
  // Thrust toward the image's top pitches the nose down, which would turn
  // a rigidly mounted downward camera toward the image's bottom; the gimbal
  // lets (1 - stabilisation) of it through. The same for roll.
  const double share = 1.0 - stabilization_;
  const double pitch = -share * std::atan(state.thrust_mps2.dot(up) / kGravity) * kDeg;
  const double roll = -share * std::atan(state.thrust_mps2.dot(right) / kGravity) * kDeg;
  return {gimbal_pitch_deg_ + pitch, gimbal_roll_deg_ + roll};
}

render::CameraPose DroneSimulator::camera_pose(const DroneState& state) const {
  const Eigen::Vector2d tilt = camera_tilt_deg(state);
  render::CameraPose pose;
  pose.position_world = state.position_m;
  pose.world_from_cam = render::nadir_world_from_cam(state.yaw_deg, tilt.x(), tilt.y());
  return pose;
}

NavigationSensors::NavigationSensors(const NavigationOptions& options, uint64_t seed)
    : options_(options), seed_(seed) {
  const auto n = normals(0);
  baro_bias_ = options_.baro_bias_m * n[0];
  compass_bias_ = options_.compass_bias_deg * n[1];
  velocity_bias_ = options_.velocity_bias_mps * Eigen::Vector3d(n[2], n[3], 0.0);
  velocity_bias_.z() = options_.velocity_bias_mps * normals(1)[0];
}

std::array<double, 4> NavigationSensors::normals(uint32_t channel) {
  // Box-Muller on two pairs of Philox uniforms: four standard normals.
  const auto u = render::philox_uniform4(seed_, render::RandomStream::kLandingSensors, step_, channel, 0);
  const double r1 = std::sqrt(-2.0 * std::log(1.0 - u[0])), r2 = std::sqrt(-2.0 * std::log(1.0 - u[2]));
  return {r1 * std::cos(2 * M_PI * u[1]), r1 * std::sin(2 * M_PI * u[1]), r2 * std::cos(2 * M_PI * u[3]),
          r2 * std::sin(2 * M_PI * u[3])};
}

NavigationReading NavigationSensors::read(const DroneState& truth, const Eigen::Vector2d& camera_tilt_deg) {
  ++step_;
  const double dt = DroneSimulator::kStep;
  const auto n = normals(2), m = normals(3);
  // First-order Gauss-Markov biases, stationary at their RMS.
  auto markov = [dt](double& bias, double rms, double time_s, double normal) {
    const double a = std::exp(-dt / time_s);
    bias = a * bias + rms * std::sqrt(1.0 - a * a) * normal;
  };
  markov(baro_bias_, options_.baro_bias_m, options_.baro_bias_time_s, n[0]);
  for (int i = 0; i < 3; ++i)
    markov(velocity_bias_[i], options_.velocity_bias_mps, options_.velocity_bias_time_s, m[i]);
  NavigationReading r;
  const double h = truth.position_m.z();
  r.height_m = h < options_.rangefinder_max_m
                   ? h + (options_.rangefinder_noise_m + options_.rangefinder_noise_ratio * h) * n[1]
                   : h + baro_bias_ + options_.baro_noise_m * n[1];
  r.velocity_mps = truth.velocity_mps + velocity_bias_ + options_.velocity_noise_mps * Eigen::Vector3d(n[2], n[3], m[3]);
  r.yaw_deg = std::remainder(truth.yaw_deg + compass_bias_, 360.0);
  const auto g = normals(4);
  r.camera_pitch_deg = camera_tilt_deg.x() + options_.gimbal_angle_noise_deg * g[0];
  r.camera_roll_deg = camera_tilt_deg.y() + options_.gimbal_angle_noise_deg * g[1];
  return r;
}

}  // namespace ldy::landing
