#pragma once
// Moving obstacles from the scan alone: small clusters of returns that stand in front of
// what is behind them, tracked from scan to scan in the map frame, with a velocity from
// their displacement over a window. A planner that knows where a walking person will be can
// pass behind it; the SLAM map, built for what stays put, cannot say.

#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sensors/lidar.hpp"

namespace activeslam::nav {

struct ObstacleTrackerParams {
  double range_max_m = 4.0;         ///< returns beyond this are not clustered
  double segment_gap_m = 0.12;      ///< neighbouring returns farther apart start a new cluster
  double max_width_m = 0.8;         ///< wider clusters (walls, furniture) are never tracked
  int min_points = 3;               ///< fewer returns than this are noise
  double foreground_m = 0.02;       ///< a cluster's neighbours must be this much farther
  double gate_m = 0.35;             ///< a cluster continues the track predicted within this
  double window_s = 1.0;            ///< velocity from the displacement over this long
  double min_span_s = 0.6;          ///< a younger track has no velocity yet
  double lost_s = 0.6;              ///< a track unseen this long is dropped
  double moving_speed_mps = 0.15;   ///< slower tracks count as static (pose noise, viewpoint)
};

struct TrackedObstacle {
  int id = 0;
  Vec2 centre_M;                ///< mean of the latest cluster's returns, map frame
  Vec2 velocity_M_mps;          ///< zero while the track spans less than min_span_s
  std::vector<Vec2> points_M;   ///< the latest cluster's returns
  bool moving = false;          ///< speed at least moving_speed_mps
};

class ObstacleTracker {
 public:
  explicit ObstacleTracker(const ObstacleTrackerParams& p = {});

  /// One scan, taken at scan.utime with the robot at X_MR. Scans must come in time order.
  const std::vector<TrackedObstacle>& update(const sensors::LaserScan& scan, const Pose2& X_RL,
                                             const Pose2& X_MR);
  void reset();
  const std::vector<TrackedObstacle>& tracks() const { return tracks_; }

  /// The returns of every moving track, carried along its velocity to each of `times_s`
  /// from the latest scan: where it will be if it keeps walking.
  std::vector<Vec2> predicted_points(const std::vector<double>& times_s) const;

 private:
  ObstacleTrackerParams p_;
  std::vector<TrackedObstacle> tracks_;
  std::vector<std::deque<std::pair<double, Vec2>>> history_;  ///< per track: (t_s, centre)
  std::vector<double> last_seen_s_;
  double now_s_ = 0;  ///< the latest scan's time
  int next_id_ = 1;
};

}  // namespace activeslam::nav
