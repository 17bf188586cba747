#include "activeslam/slam/dead_reckoning.hpp"

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>

namespace activeslam::slam {

DeadReckoning::DeadReckoning(const sensors::OdometryParams& noise) : noise_(noise) {}

void DeadReckoning::initialize(const Pose2& X_MR) {
  X_MR_init_ = X_MR;
  X_MO_.reset();
  cov_.fill(0.0);
}

PoseEstimate DeadReckoning::update(const sensors::OdometryReading& odom) {
  if (!X_MR_init_) throw std::logic_error("DeadReckoning::update before initialize()");
  if (!X_MO_) {
    // Odometry that starts at the identity leaves the start pose exactly as given.
    const bool at_origin = odom.X_OR.x == 0.0 && odom.X_OR.y == 0.0 && odom.X_OR.yaw == 0.0;
    X_MO_ = at_origin ? *X_MR_init_ : *X_MR_init_ * odom.X_OR.inverse();
    X_OR_prev_ = odom.X_OR;
  }
  const Pose2 X_MR = *X_MO_ * odom.X_OR;

  // Covariance: linearised odometry motion model over the increment since the last reading.
  const sensors::RtrMotion m = sensors::decompose(X_OR_prev_.inverse() * odom.X_OR);
  const Pose2 prev = *X_MO_ * X_OR_prev_;
  const double th = prev.yaw + m.rot1_rad, c = std::cos(th), s = std::sin(th);
  Eigen::Matrix3d G, V, Mn, P;
  G << 1, 0, -m.trans_m * s, 0, 1, m.trans_m * c, 0, 0, 1;
  V << -m.trans_m * s, c, 0, m.trans_m * c, s, 0, 1, 0, 1;
  const auto& a = noise_.alpha;
  const double r1 = m.rot1_rad * m.rot1_rad, r2 = m.rot2_rad * m.rot2_rad,
               t = m.trans_m * m.trans_m;
  Mn.setZero();
  Mn(0, 0) = a[0] * r1 + a[1] * t;
  Mn(1, 1) = a[2] * t + a[3] * (r1 + r2);
  Mn(2, 2) = a[0] * r2 + a[1] * t;
  P = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(cov_.data());
  P = G * P * G.transpose() + V * Mn * V.transpose();
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(cov_.data()) = P;
  X_OR_prev_ = odom.X_OR;

  PoseEstimate e;
  e.utime = odom.utime;
  e.X_MR = X_MR;
  e.covariance = cov_;
  return e;
}

}  // namespace activeslam::slam
