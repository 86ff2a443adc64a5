#include "render/wind.h"

#include <algorithm>
#include <cmath>

#include "render/random.h"

namespace ldy::render {

WindModel::WindModel(const WindSpec& spec, uint64_t seed, double duration_s, double altitude_m) {
  const double mean = spec.mean_mps;
  const double gust_rms = spec.gust_mps >= 0.0 ? spec.gust_mps : (mean > 0.0 ? 0.15 * mean + 0.1 : 0.0);
  if (mean <= 0.0 && gust_rms <= 0.0) return;
  // Dryden scale lengths at low altitude (h in feet): L_u = L_v = h / (0.177 + 0.000823 h)^1.2.
  const double h_ft = std::max(altitude_m, 1.0) / 0.3048;
  const double scale_m = 0.3048 * h_ft / std::pow(0.177 + 0.000823 * h_ft, 1.2);
  const double airspeed = std::max(mean, 1.0);
  // Exact discretisation of the first-order Dryden filter: a stationary
  // process of RMS gust_rms with correlation time L / V.
  const double a = std::exp(-airspeed * kStep / scale_m);
  const double b = gust_rms * std::sqrt(1.0 - a * a);
  const double dir = spec.direction_deg * M_PI / 180.0;
  const Eigen::Vector2d along(std::cos(dir), std::sin(dir)), across(-std::sin(dir), std::cos(dir));
  // The drone holds position: a damped spring (omega, zeta) against the push
  // of the gusts through its drag time constant; it tilts to accelerate.
  constexpr double kDragTime = 1.5, kOmega = 1.2, kZeta = 0.7, kGravity = 9.81;
  const double tilt_share = 1.0 - std::clamp(spec.gimbal_stabilization, 0.0, 1.0);
  constexpr double kWarmup = 30.0;
  start_s_ = -2.0;
  const int warm = int(kWarmup / kStep), count = int((duration_s + 4.0) / kStep) + 2;
  Eigen::Vector2d gust = Eigen::Vector2d::Zero(), pos = Eigen::Vector2d::Zero(), vel = Eigen::Vector2d::Zero();
  double yaw_gust = 0.0;
  samples_.reserve(count);
  for (int i = -warm; i < count; ++i) {
    const auto u = philox_uniform4(seed, RandomStream::kWind, uint32_t(i + warm), 0, 0);
    auto normal = [](double u1, double u2) { return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * M_PI * u2); };
    gust = a * gust + b * Eigen::Vector2d(normal(u[0], u[1]), normal(u[2], u[3]));
    const auto w = philox_uniform4(seed, RandomStream::kWind, uint32_t(i + warm), 1, 0);
    yaw_gust = a * yaw_gust + std::sqrt(1.0 - a * a) * normal(w[0], w[1]);
    // Relative air velocity pushes; the controller pulls back to the set point.
    const Eigen::Vector2d gust_world = gust.x() * along + gust.y() * across;
    const Eigen::Vector2d control = -kOmega * kOmega * pos - 2.0 * kZeta * kOmega * vel;
    const Eigen::Vector2d accel = (gust_world - vel) / kDragTime + control;
    vel += accel * kStep;
    pos += vel * kStep;
    if (i < 0) continue;
    // The airframe tilts toward its acceleration (and leans into the mean
    // wind, which the gimbal cancels in steady state); the camera keeps a share.
    CameraJitter j;
    j.dx_m = pos.x();
    j.dy_m = pos.y();
    const double deg = 180.0 / M_PI;
    j.roll_deg = tilt_share * std::atan(accel.x() / kGravity) * deg;
    j.pitch_deg = tilt_share * std::atan(accel.y() / kGravity) * deg;
    j.yaw_deg = tilt_share * 4.0 * (gust_rms / std::max(airspeed, 1.0)) * yaw_gust;
    samples_.push_back(j);
  }
}

CameraJitter WindModel::at(double time_s) const {
  if (samples_.empty()) return {};
  const double x = std::clamp((time_s - start_s_) / kStep, 0.0, double(samples_.size() - 1));
  const size_t i = std::min(size_t(x), samples_.size() - 2);
  const double f = x - double(i);
  const CameraJitter& p = samples_[i];
  const CameraJitter& q = samples_[i + 1];
  auto mix = [f](double a, double b) { return a + (b - a) * f; };
  return {mix(p.dx_m, q.dx_m), mix(p.dy_m, q.dy_m), mix(p.roll_deg, q.roll_deg), mix(p.pitch_deg, q.pitch_deg),
          mix(p.yaw_deg, q.yaw_deg)};
}

}  // namespace ldy::render
