// A constant-velocity Kalman filter (Eigen) on the marker's centre and size
// in pixels. State: x, y, vx, vy, s, vs (s = the box's mean side). The
// process noise is a white-noise acceleration of `accel_px_s2` (centre) and
// `scale_accel_px_s2` (size), so the filter is frame-rate aware: dt comes from
// the frames' timestamps.
#pragma once

#include <Eigen/Core>

namespace ldy::tracker {

struct KalmanOptions {
  double accel_px_s2 = 400.0;        // centre acceleration noise (wind gusts, drift)
  double scale_accel_px_s2 = 100.0;  // size acceleration noise (descent)
  double measurement_px = 2.0;       // centre measurement noise (detector box centre)
  double measurement_scale_px = 4.0; // size measurement noise
  double refined_measurement_px = 0.5;  // centre noise after Profile Checker v2
  double initial_speed_px_s = 200.0;    // velocity uncertainty when a track starts
};

class MarkerKalman {
 public:
  explicit MarkerKalman(KalmanOptions options = {});

  bool initialised() const { return initialised_; }
  void reset() { initialised_ = false; }
  void initialise(const Eigen::Vector2d& centre_px, double size_px);

  // Advances the state by dt seconds.
  void predict(double dt_s);
  // Fuses a centre (and size) measurement with the given centre noise.
  void update(const Eigen::Vector2d& centre_px, double size_px, double centre_noise_px);

  Eigen::Vector2d centre() const { return state_.segment<2>(0); }
  Eigen::Vector2d velocity() const { return state_.segment<2>(2); }
  double size() const { return state_(4); }
  // Squared Mahalanobis distance of a centre measurement from the prediction.
  double centre_distance2(const Eigen::Vector2d& centre_px, double centre_noise_px) const;
  // Standard deviation of the predicted centre (the larger axis), px.
  double centre_sigma_px() const;

 private:
  KalmanOptions options_;
  bool initialised_ = false;
  Eigen::Matrix<double, 6, 1> state_;
  Eigen::Matrix<double, 6, 6> covariance_;
};

}  // namespace ldy::tracker
