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
  const double q = options_.accel_px_s2 * options_.accel_px_s2, qs = options_.scale_accel_px_s2 * options_.scale_accel_px_s2;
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

}  // namespace ldy::tracker
