// Wind jitter: Dryden turbulence (MIL-F-8785C, low altitude, first-order
// shaping filters) driven by the mean wind, moving a position-holding drone
// and tilting it; the gimbal removes most of the tilt. A seeded, precomputed
// time series: the same seed gives the same jitter whatever the thread count.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "render/scene_description.h"

namespace ldy::render {

// The Dryden gust velocity alone (world x, y, m/s), about the mean wind: a
// seeded, stationary first-order process sampled every 10 ms. WindModel below
// drives its position-holding drone with it; the closed-loop landing
// (landing/) drives its simulated drone.
class DrydenGusts {
 public:
  static constexpr double kStep = 0.01;  // seconds
  // Samples i = 0 .. count-1 after `warmup_samples` draws to reach the
  // stationary state; `altitude_m` sets the turbulence scale length.
  DrydenGusts(const WindSpec& spec, uint64_t seed, double altitude_m);
  double gust_rms_mps() const { return gust_rms_; }
  // The mean wind vector (world x, y).
  Eigen::Vector2d mean_mps() const;
  // Draws the next sample (the first call gives sample 0 of the warm-up):
  // the gust in world x, y, and the normalised yaw gust (unit RMS).
  void next(Eigen::Vector2d& gust_world, double& yaw_gust);

 private:
  uint64_t seed_;
  double mean_ = 0.0, gust_rms_ = 0.0, a_ = 0.0, b_ = 0.0;
  Eigen::Vector2d along_, across_, gust_ = Eigen::Vector2d::Zero();
  double yaw_gust_ = 0.0;
  uint32_t index_ = 0;
};

struct CameraJitter {
  double dx_m = 0.0, dy_m = 0.0;     // horizontal displacement of the camera
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;  // residual camera attitude
};

class WindModel {
 public:
  // Covers [-2 s, duration + 2 s]; `altitude_m` sets the turbulence scale.
  WindModel(const WindSpec& spec, uint64_t seed, double duration_s, double altitude_m);
  CameraJitter at(double time_s) const;  // linear between 100 Hz samples
  bool active() const { return !samples_.empty(); }

 private:
  static constexpr double kStep = 0.01;  // seconds
  double start_s_ = 0.0;
  std::vector<CameraJitter> samples_;
};

}  // namespace ldy::render
