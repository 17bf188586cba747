#pragma once
// A reactive goal-seeking controller: steer toward the goal along the freest corridor the
// lidar shows, slow down near obstacles, turn in place when boxed in. It is the goal_seeker
// mode, the simplest baseline the learned and map-based planners are compared against. Uses only what a real robot has: a scan, a pose estimate, the goal.

#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sensors/lidar.hpp"

namespace activeslam::nav {

struct Twist {
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

struct GoalSeekerParams {
  double robot_radius_m = 0.177;
  double safety_margin_m = 0.12;    ///< corridor half-width = radius + margin
  double lookahead_m = 1.5;         ///< obstacles farther than this along a heading are ignored
  double stop_distance_m = 0.25;    ///< no forward motion when the way ahead is this short
  double max_speed_mps = 0.4;       ///< the paper's fastest action
  double max_yaw_rate_radps = 1.2;
  double heading_gain = 1.8;        ///< omega = gain * heading error, rad/s per rad
  double candidate_step_rad = 0.087;  ///< about 5 degrees between candidate headings
  double clearance_weight = 3.0;    ///< cost of a blocked corridor vs. a radian of detour
  double commitment_weight = 0.4;   ///< cost per radian of leaving the last chosen direction
  double arrived_m = 0.1;           ///< stop when the estimate is this close to the goal
};

class GoalSeeker {
 public:
  explicit GoalSeeker(const GoalSeekerParams& params = {});

  /// X_WR: the robot's pose estimate; goal in the same frame; scan in the laser frame,
  /// mounted at X_RL. Non-finite ranges follow REP-117 (+inf free, -inf touching), NaN
  /// beams are ignored.
  Twist command(const Pose2& X_WR, const Vec2& goal, const sensors::LaserScan& scan,
                const Pose2& X_RL = {});

  /// Forgets the direction it had committed to (for a new goal or episode).
  void reset() { has_last_ = false; }

  /// Free distance along heading `heading_rad` (robot frame) for a robot-wide corridor.
  double free_distance(const sensors::LaserScan& scan, const Pose2& X_RL,
                       double heading_rad) const;

 private:
  double free_distance(const std::vector<Vec2>& points_R, double heading_rad) const;
  GoalSeekerParams p_;
  double last_heading_W_ = 0.0;  // world-frame direction chosen last time
  bool has_last_ = false;
};

}  // namespace activeslam::nav
