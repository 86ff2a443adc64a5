// Wind jitter: Dryden turbulence (MIL-F-8785C, low altitude, first-order
// shaping filters) driven by the mean wind, moving a position-holding drone
// and tilting it; the gimbal removes most of the tilt. A seeded, precomputed
// time series: the same seed gives the same jitter whatever the thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "render/scene_description.h"

namespace ldy::render {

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
