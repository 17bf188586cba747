#pragma once
// Odometry-only pose estimation: the robot's pose in the map is the start pose composed with
// the odometry, and its covariance grows by the linearised odometry motion model (the EKF
// prediction step of Probabilistic Robotics, ch. 7, with the model of Table 5.6). It is the
// baseline that SLAM must beat (--estimator dead_reckoning).

#include <array>
#include <cstdint>
#include <optional>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sensors/odometry.hpp"

namespace activeslam::slam {

struct PoseEstimate {
  std::int64_t utime = 0;
  Pose2 X_MR;                         ///< robot in the map frame
  std::array<double, 9> covariance{}; ///< of (x, y, yaw), row-major
  int num_particles = 0;
  double effective_sample_size = 0.0;
};

class DeadReckoning {
 public:
  /// `noise`: the motion model the covariance is grown with (the same alphas as the robot's
  /// odometry noise, when known).
  explicit DeadReckoning(const sensors::OdometryParams& noise);

  /// Sets where the robot is in the map; the next odometry reading anchors the odom frame.
  void initialize(const Pose2& X_MR);
  bool initialized() const { return X_MR_init_.has_value(); }

  /// Folds in one odometry reading and returns the estimate at its time.
  /// Throws std::logic_error before initialize().
  PoseEstimate update(const sensors::OdometryReading& odom);

 private:
  sensors::OdometryParams noise_;
  std::optional<Pose2> X_MR_init_;
  std::optional<Pose2> X_MO_;      // odom frame in the map, fixed once anchored
  Pose2 X_OR_prev_;
  std::array<double, 9> cov_{};
};

}  // namespace activeslam::slam
