#pragma once
// What the navigation stack needs from a pose estimator, whatever it is: dead reckoning or
// the particle filter. Plain structs only.

#include <optional>
#include <string>

#include "activeslam/sensors/lidar.hpp"
#include "activeslam/sensors/odometry.hpp"
#include "activeslam/slam/dead_reckoning.hpp"
#include "activeslam/slam/occupancy_grid.hpp"

namespace activeslam::slam {

class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  virtual std::string name() const = 0;
  /// Where the robot is in the map when it starts.
  virtual void initialize(const Pose2& X_MR) = 0;
  virtual bool initialized() const = 0;
  /// One control step: the scan and the odometry taken at the same time.
  virtual PoseEstimate update(const sensors::LaserScan& scan,
                              const sensors::OdometryReading& odom) = 0;
  /// The map built so far, if the estimator builds one.
  virtual std::optional<OccupancyGrid> map() const { return std::nullopt; }
};

/// DeadReckoning behind the PoseEstimator interface (it ignores the scans).
class DeadReckoningEstimator : public PoseEstimator {
 public:
  explicit DeadReckoningEstimator(const sensors::OdometryParams& noise) : dr_(noise) {}
  std::string name() const override { return "dead_reckoning"; }
  void initialize(const Pose2& X_MR) override { dr_.initialize(X_MR); }
  bool initialized() const override { return dr_.initialized(); }
  PoseEstimate update(const sensors::LaserScan&, const sensors::OdometryReading& odom) override {
    return dr_.update(odom);
  }

 private:
  DeadReckoning dr_;
};

}  // namespace activeslam::slam
