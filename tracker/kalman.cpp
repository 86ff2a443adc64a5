#include "tracker/kalman.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace ldy::tracker {

MarkerKalman::MarkerKalman(KalmanOptions options) : options_(options) {
  state_.setZero();
  covariance_.setIdentity();
}

void MarkerKalman::initialise(const Eigen::Vector2d& centre_px, double size_px) {
  state_ << centre_px.x(), centre_px.y(), 0.0, 0.0, size_px, 0.0;
  covariance_.setZero();
  covariance_.diagonal() << std::pow(options_.measurement_px, 2), std::pow(options_.measurement_px, 2),
      std::pow(options_.initial_speed_px_s, 2), std::pow(options_.initial_speed_px_s, 2),
      std::pow(options_.measurement_scale_px, 2), std::pow(0.5 * size_px + 5.0, 2);
  initialised_ = true;
}

void MarkerKalman::predict(double dt) {
  if (!initialised_) return;
  dt = std::max(dt, 0.0);
  Eigen::Matrix<double, 6, 6> F = Eigen::Matrix<double, 6, 6>::Identity();
  F(0, 2) = F(1, 3) = F(4, 5) = dt;
  // Discrete white-noise acceleration for each position/velocity pair.
  const double dt2 = dt * dt, dt3 = dt2 * dt / 2, dt4 = dt2 * dt2 / 4;
  Eigen::Matrix<double, 6, 6> Q = Eigen::Matrix<double, 6, 6>::Zero();
  const double accel = options_.accel_px_s2 + options_.accel_per_px_s2 * std::max(0.0, state_(4));
  const double q = accel * accel, qs = options_.scale_accel_px_s2 * options_.scale_accel_px_s2;
  for (int axis = 0; axis < 2; ++axis) {
    Q(axis, axis) = dt4 * q;
    Q(axis, axis + 2) = Q(axis + 2, axis) = dt3 * q;
    Q(axis + 2, axis + 2) = dt2 * q;
  }
  Q(4, 4) = dt4 * qs;
  Q(4, 5) = Q(5, 4) = dt3 * qs;
  Q(5, 5) = dt2 * qs;
  state_ = F * state_;
  covariance_ = F * covariance_ * F.transpose() + Q;
}

void MarkerKalman::update(const Eigen::Vector2d& centre_px, double size_px, double centre_noise_px) {
  if (!initialised_) {
    initialise(centre_px, size_px);
    return;
  }
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H(0, 0) = H(1, 1) = H(2, 4) = 1.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  R(0, 0) = R(1, 1) = centre_noise_px * centre_noise_px;
  R(2, 2) = std::pow(options_.measurement_scale_px + 0.05 * size_px, 2);
  const Eigen::Vector3d z(centre_px.x(), centre_px.y(), size_px);
  const Eigen::Vector3d innovation = z - H * state_;
  const Eigen::Matrix3d S = H * covariance_ * H.transpose() + R;
  const Eigen::Matrix<double, 6, 3> K = covariance_ * H.transpose() * S.inverse();
  state_ += K * innovation;
  // Joseph form keeps the covariance symmetric and positive.
  const Eigen::Matrix<double, 6, 6> I_KH = Eigen::Matrix<double, 6, 6>::Identity() - K * H;
  covariance_ = I_KH * covariance_ * I_KH.transpose() + K * R * K.transpose();
}

double MarkerKalman::centre_distance2(const Eigen::Vector2d& centre_px, double centre_noise_px) const {
  const Eigen::Matrix2d S =
      covariance_.block<2, 2>(0, 0) + Eigen::Matrix2d::Identity() * centre_noise_px * centre_noise_px;
  const Eigen::Vector2d d = centre_px - centre();
  return d.dot(S.inverse() * d);
}

double MarkerKalman::centre_sigma_px() const {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance_.block<2, 2>(0, 0));
  return std::sqrt(std::max(0.0, solver.eigenvalues().maxCoeff()));
}

namespace {

// a - b on the circle, in (-180, 180].
double angle_minus_deg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

}  // namespace

void HeadingKalman::reset() {
  initialised_ = false;
  rejected_.clear();
}

void HeadingKalman::predict(double dt) {
  if (!initialised_) return;
  dt = std::max(dt, 0.0);
  Eigen::Matrix2d F = Eigen::Matrix2d::Identity();
  F(0, 1) = dt;
  const double q = options_.accel_deg_s2 * options_.accel_deg_s2;
  Eigen::Matrix2d Q;
  Q << dt * dt * dt * dt / 4 * q, dt * dt * dt / 2 * q, dt * dt * dt / 2 * q, dt * dt * q;
  state_ = F * state_;
  covariance_ = F * covariance_ * F.transpose() + Q;
}

bool HeadingKalman::update(double heading_deg, double noise_deg) {
  const double r = noise_deg * noise_deg;
  auto start = [&](double at) {
    state_ << at, 0.0;
    covariance_ << r, 0.0, 0.0, options_.initial_rate_deg_s * options_.initial_rate_deg_s;
    initialised_ = true;
    rejected_.clear();
  };
  if (!initialised_) {
    start(heading_deg);
    return true;
  }
  const double innovation = angle_minus_deg(heading_deg, state_(0));
  const double s = covariance_(0, 0) + r;
  const double gate = std::clamp(std::sqrt(options_.gate_chi2 * s), options_.gate_min_deg, options_.gate_max_deg);
  if (std::abs(innovation) > gate) {
    rejected_.push_back(heading_deg);
    const bool agree = std::all_of(rejected_.begin(), rejected_.end(), [&](double h) {
      return std::abs(angle_minus_deg(h, heading_deg)) <= options_.restart_agree_deg;
    });
    if (!agree) rejected_ = {heading_deg};
    if (static_cast<int>(rejected_.size()) < options_.restart_after) return false;
    start(heading_deg);
    return true;
  }
  rejected_.clear();
  const Eigen::Vector2d K = covariance_.col(0) / s;
  state_ += K * innovation;
  const Eigen::Matrix2d I_KH = Eigen::Matrix2d::Identity() - K * Eigen::RowVector2d(1.0, 0.0);
  covariance_ = I_KH * covariance_ * I_KH.transpose() + K * r * K.transpose();
  state_(0) = angle_minus_deg(state_(0), 0.0);
  return true;
}

double HeadingKalman::heading_deg() const {
  const double a = std::fmod(state_(0), 360.0);
  return a < 0.0 ? a + 360.0 : a;
}

double HeadingKalman::sigma_deg() const { return std::sqrt(std::max(0.0, covariance_(0, 0))); }

}  // namespace ldy::tracker
