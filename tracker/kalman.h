// Two Kalman filters (Eigen): the marker's centre and size, and its heading.
//
// MarkerKalman, a constant-velocity filter on the marker's centre and size
// in pixels. State: x, y, vx, vy, s, vs (s = the box's mean side). The
// process noise is a white-noise acceleration of `accel_px_s2` (centre) and
// `scale_accel_px_s2` (size), so the filter is frame-rate aware: dt comes from
// the frames' timestamps.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ldy::tracker {

struct KalmanOptions {
  double accel_px_s2 = 400.0;        // centre acceleration noise (wind gusts, drift)
  // ... plus this much per pixel of marker size: a gust's 2 m/s^2 is 2 px/s^2
  // per pixel of a 1 m sheet, more pixels the closer the marker.
  double accel_per_px_s2 = 2.0;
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

struct HeadingOptions {
  double accel_deg_s2 = 90.0;         // heading acceleration noise (yaw manoeuvres, gusts)
  double initial_rate_deg_s = 30.0;   // rate uncertainty when the filter starts
  double gate_chi2 = 10.83;           // 99.9 % of a 1-D Gaussian
  double gate_min_deg = 10.0;         // never gate tighter than this
  double gate_max_deg = 60.0;         // nor looser: a flip (180 degrees) is always out
  int restart_after = 4;              // this many rejected measurements in a row that agree
  double restart_agree_deg = 15.0;    //   within this of each other restart the filter there
};

// The marker's heading in the image (degrees, CCW as displayed) and its rate,
// constant-rate, on a wrapped angle: innovations are taken on the circle. A
// measurement outside the gate (a wedge found in the wrong place, a decoy) is
// rejected; several in a row that agree mean the filter was wrong, and it
// restarts from them.
class HeadingKalman {
 public:
  explicit HeadingKalman(HeadingOptions options = {}) : options_(options) {}

  bool initialised() const { return initialised_; }
  void reset();
  void predict(double dt_s);
  // Fuses a heading measurement with the given noise (standard deviation,
  // degrees). Returns false when the gate rejected it (true when it
  // restarted the filter).
  bool update(double heading_deg, double noise_deg);

  double heading_deg() const;  // in [0, 360)
  double rate_deg_s() const { return state_(1); }
  double sigma_deg() const;

 private:
  HeadingOptions options_;
  bool initialised_ = false;
  Eigen::Vector2d state_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Identity();
  std::vector<double> rejected_;  // the rejected measurements since the last accepted one
};

}  // namespace ldy::tracker
