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
#include "activeslam/slam/occupancy_grid.hpp"

namespace activeslam::nav {

struct ObstacleTrackerParams {
  double range_max_m = 4.0;         ///< returns beyond this are not clustered
  double segment_gap_m = 0.12;      ///< neighbouring returns farther apart start a new cluster
  /// ... or, where more, farther apart than this many times the beams' spacing at the nearer
  /// one's range (0: off): at 8 m one degree is 0.14 m, and a person's returns must still join
  /// (an adaptive breakpoint, Borges & Aldon 2004).
  double segment_gap_beams = 0.0;
  double max_width_m = 0.8;         ///< wider clusters (walls, furniture) are never tracked
  int min_points = 3;               ///< fewer returns than this are noise
  double foreground_m = 0.02;       ///< a cluster's neighbours must be this much farther
  double gate_m = 0.35;             ///< a cluster continues the track predicted within this
  double window_s = 1.0;            ///< velocity from the displacement over this long
  double min_span_s = 0.6;          ///< a younger track has no velocity yet
  double lost_s = 0.6;              ///< a track unseen this long is dropped
  double moving_speed_mps = 0.15;   ///< slower tracks count as static (pose noise, viewpoint)
  /// With a map: a cluster whose returns mostly (structure_fraction) end within one cell of a
  /// cell at least structure_occupied_pct occupied is part of what the map holds (a door's
  /// jamb, a wall's end), whose outline slides as the viewpoint changes; it never moves.
  int structure_occupied_pct = 80;
  double structure_fraction = 0.5;
};

struct TrackedObstacle {
  int id = 0;
  Vec2 centre_M;                ///< mean of the latest cluster's returns, map frame
  Vec2 velocity_M_mps;          ///< zero while the track spans less than min_span_s
  std::vector<Vec2> points_M;   ///< the latest cluster's returns
  std::vector<int> beams;       ///< their beams in the latest scan (empty when it missed the track)
  bool moving = false;          ///< speed at least moving_speed_mps
  bool has_moved = false;       ///< moving at some update of its life (a person who stopped)
  bool has_velocity = false;    ///< spans min_span_s: its velocity is measured
  bool structure = false;       ///< its latest cluster lies on the map's occupied cells
};

class ObstacleTracker {
 public:
  explicit ObstacleTracker(const ObstacleTrackerParams& p = {});

  /// One scan, taken at scan.utime with the robot at X_MR. Scans must come in time order.
  /// `map` (optional, in the frame of X_MR): clusters on its well-established occupied cells
  /// are static structure.
  const std::vector<TrackedObstacle>& update(const sensors::LaserScan& scan, const Pose2& X_RL,
                                             const Pose2& X_MR,
                                             const slam::OccupancyGrid* map = nullptr);
  void reset();
  const std::vector<TrackedObstacle>& tracks() const { return tracks_; }

  /// `scan` (the one of the latest update) with the beams of every track seen in it that may
  /// walk made NaN (no return known): what a map of what stays put should be built from.
  /// A track may walk unless it lies on the map's structure, or it has been watched for
  /// min_span_s and never moved.
  sensors::LaserScan without_movers(const sensors::LaserScan& scan) const;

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
