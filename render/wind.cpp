#include "render/wind.h"

#include <algorithm>
#include <cmath>

#include "render/random.h"

namespace ldy::render {

DrydenGusts::DrydenGusts(const WindSpec& spec, uint64_t seed, double altitude_m) : seed_(seed) {
  mean_ = spec.mean_mps;
  gust_rms_ = spec.gust_mps >= 0.0 ? spec.gust_mps : (mean_ > 0.0 ? 0.15 * mean_ + 0.1 : 0.0);
  // Dryden scale lengths at low altitude (h in feet): L_u = L_v = h / (0.177 + 0.000823 h)^1.2.
  const double h_ft = std::max(altitude_m, 1.0) / 0.3048;
  const double scale_m = 0.3048 * h_ft / std::pow(0.177 + 0.000823 * h_ft, 1.2);
  const double airspeed = std::max(mean_, 1.0);
  // Exact discretisation of the first-order Dryden filter: a stationary
  // process of RMS gust_rms with correlation time L / V.
  a_ = std::exp(-airspeed * kStep / scale_m);
  b_ = gust_rms_ * std::sqrt(1.0 - a_ * a_);
  const double dir = spec.direction_deg * M_PI / 180.0;
  along_ = {std::cos(dir), std::sin(dir)};
  across_ = {-std::sin(dir), std::cos(dir)};
}

Eigen::Vector2d DrydenGusts::mean_mps() const { return mean_ * along_; }

void DrydenGusts::next(Eigen::Vector2d& gust_world, double& yaw_gust) {
  auto normal = [](double u1, double u2) { return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * M_PI * u2); };
  const auto u = philox_uniform4(seed_, RandomStream::kWind, index_, 0, 0);
  gust_ = a_ * gust_ + b_ * Eigen::Vector2d(normal(u[0], u[1]), normal(u[2], u[3]));
  const auto w = philox_uniform4(seed_, RandomStream::kWind, index_, 1, 0);
  yaw_gust_ = a_ * yaw_gust_ + std::sqrt(1.0 - a_ * a_) * normal(w[0], w[1]);
  ++index_;
  gust_world = gust_.x() * along_ + gust_.y() * across_;
  yaw_gust = yaw_gust_;
}

WindModel::WindModel(const WindSpec& spec, uint64_t seed, double duration_s, double altitude_m) {
  DrydenGusts gusts(spec, seed, altitude_m);
  if (spec.mean_mps <= 0.0 && gusts.gust_rms_mps() <= 0.0) return;
  const double gust_rms = gusts.gust_rms_mps();
  const double airspeed = std::max(spec.mean_mps, 1.0);
  // The drone holds position: a damped spring (omega, zeta) against the push
  // of the gusts through its drag time constant; it tilts to accelerate.
  constexpr double kDragTime = 1.5, kOmega = 1.2, kZeta = 0.7, kGravity = 9.81;
  const double tilt_share = 1.0 - std::clamp(spec.gimbal_stabilization, 0.0, 1.0);
  constexpr double kWarmup = 30.0;
  start_s_ = -2.0;
  const int warm = int(kWarmup / kStep), count = int((duration_s + 4.0) / kStep) + 2;
  Eigen::Vector2d pos = Eigen::Vector2d::Zero(), vel = Eigen::Vector2d::Zero();
  samples_.reserve(count);
  for (int i = -warm; i < count; ++i) {
    Eigen::Vector2d gust_world;
    double yaw_gust;
    gusts.next(gust_world, yaw_gust);
    // Relative air velocity pushes; the controller pulls back to the set point.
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
