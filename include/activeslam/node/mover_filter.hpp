#pragma once
// What the particle filter is given of each scan: the scan without the returns of what may
// walk. A person walking beside the robot is otherwise matched against and painted into
// every particle's map, and one who walks along a corridor with the robot drags its pose
// along (docs/slam.md). The tracker (nav::ObstacleTracker) follows clusters on the filter's
// own pose and its latest map; ObstacleTracker::without_movers says which beams are withheld.

#include <cstdint>
#include <optional>

#include "activeslam/common/pose2.hpp"
#include "activeslam/nav/obstacle_tracker.hpp"
#include "activeslam/sensors/lidar.hpp"
#include "activeslam/sensors/odometry.hpp"
#include "activeslam/slam/occupancy_grid.hpp"
#include "activeslam/slam/pose_estimator.hpp"

namespace activeslam::node {

class MoverFilter {
 public:
  explicit MoverFilter(const Pose2& X_RL) : X_RL_(X_RL) {}

  /// The filter starts (again) at X_MR: nothing is tracked, no map is known.
  void restart(const Pose2& X_MR);
  /// `scan` without the beams of what may walk, tracked at the filter's latest pose carried
  /// on by the odometry since (the start pose before the first estimate).
  sensors::LaserScan filter(const sensors::LaserScan& scan, const sensors::OdometryReading& odom);
  /// The estimate the filter gave for the step whose odometry was `odom`.
  void estimated(const Pose2& X_MR, const sensors::OdometryReading& odom);
  /// The filter's map as last published (structure the tracker never takes for a walker).
  void set_map(slam::OccupancyGrid map) { map_ = std::move(map); }
  /// Where no MAP is published: the estimator's map taken at map_rate_hz of sensor time, as
  /// SlamNode's MAP would carry it, after the update of the step at `utime`.
  void refresh_map(const slam::PoseEstimator& estimator, std::int64_t utime, double map_rate_hz);
  /// Beams withheld so far.
  std::uint64_t withheld_beams() const { return withheld_beams_; }

 private:
  Pose2 X_RL_;
  nav::ObstacleTracker tracker_;
  std::optional<slam::OccupancyGrid> map_;
  Pose2 X_MR_;                 // the latest estimate (or the start) ...
  std::optional<Pose2> X_OR_;  // ... and the odometry then
  std::int64_t map_utime_ = -1;  // refresh_map's latest map
  std::uint64_t withheld_beams_ = 0;
};

}  // namespace activeslam::node
