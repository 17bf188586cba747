#pragma once
// The dynamic window approach (Fox, Burgard and Thrun 1997) as a local planner: sample
// (v, omega) pairs, roll each arc forward, drop those that bring the robot's disc within a
// safety margin of a scan point, and score the rest by heading toward a target, clearance and
// speed. Continuous commands; turning in place when nothing else is safe.

#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/nav/goal_seeker.hpp"

namespace activeslam::nav {

struct DwaParams {
  double robot_radius_m = 0.177;
  double safety_m = 0.06;          ///< an arc closer than radius + this to a point is refused
  /// A robot already within radius + safety_m of a point may drive arcs that come no nearer
  /// to it than this less than it is now.
  double keep_slack_m = 0.005;
  double max_speed_mps = 0.4;      ///< the paper's fastest action, for a fair comparison
  double max_yaw_rate_radps = 1.0;
  int speed_samples = 5;
  int yaw_rate_samples = 15;
  double horizon_s = 1.5;
  /// Slow arcs rolled out this far at least (0: off), so that creeping at an obstacle does not
  /// count as safe. Off by default: long roll-outs of slow, sharp arcs loop round on
  /// themselves, and near the goal that made the robot dither (SPL 0.87 -> 0.72, two_static).
  double min_arc_m = 0.0;
  double sim_dt_s = 0.1;
  /// Also sample v = 0: turning in place and waiting, for a person crossing ahead or a dead
  /// end. Scored like any arc, so it drives only when no moving arc scores higher.
  bool allow_stop = false;
  /// With allow_stop and moving obstacles about: an arc whose end is not at least
  /// wait_min_progress x its length nearer the target than the robot is wanders, and the
  /// best safe stop (or turn in place) beats it unless a safe arc that does gain scores higher.
  bool wait_for_movers = false;
  double wait_min_progress = 0.25;
  /// An arc closer than radius + this to where a moving obstacle will be is refused: a
  /// person's predicted position is less sure than a wall's.
  double moving_safety_m = 0.25;
  /// Against moving obstacles each arc is followed by driving straight on, to this long: a
  /// sidestep is a turn and then straight, and a person walking at the robot must be seen
  /// coming sooner than an arc's horizon_s. Waiting is checked as long: a robot that waits in
  /// a corridor's lane must see the person who walks down it while there is still time to
  /// get out of the lane (a person and the robot close at 0.9 m/s; 3 s is 2.7 m of corridor).
  double moving_horizon_s = 5.0;
  /// When every arc is refused, an escape arc must keep clear of what stays put for at
  /// least this long (a control period and a margin): it is driven that long before the
  /// next decision, and then stopped short of the wall it leads to.
  double escape_commit_s = 0.4;
  /// The escape's arcs are sampled up to these (0: max_speed_mps, max_yaw_rate_radps): the
  /// robot gets out of the way of a person faster than its cruising speed, close behind it or
  /// crossing, only by moving faster than it cruises.
  double escape_max_speed_mps = 0.0;
  double escape_max_yaw_rate_radps = 0.0;
  /// When every forward escape arc, and waiting, comes within safety_m of a mover, the escape
  /// also tries arcs backwards up to this speed (0: never): a person walking at a robot that
  /// faces them is got out of the way of soonest by backing off to the side, where a forward
  /// escape must first turn round.
  double escape_reverse_speed_mps = 0.0;
  double heading_weight = 1.0;
  double clearance_weight = 0.5;   ///< per metre of clearance, counted up to 1 m
  double speed_weight = 0.4;
};

/// Where moving obstacles will be: points_R[k] at (k + 1) * sim_dt_s from now, in the robot
/// frame of now; past the last entry the last one holds.
struct MovingObstacles {
  std::vector<std::vector<Vec2>> points_R;
};

/// The least of std::hypot(o.x - x, o.y - y) over `points`, bit for bit, found by squared
/// distances with hypot only for the nearest few; +infinity for none.
double nearest_distance_m(const std::vector<Vec2>& points, double x, double y);

/// How near an arc may come to what stays put (`obstacles_R`, robot frame): radius + safety, or,
/// for a robot already nearer (pushed there, or a door's jamb it turned in to), no nearer than
/// it is less keep_slack_m. Otherwise every arc is refused, and the robot turns in place beside
/// the jamb for good.
double still_keep_distance_m(const std::vector<Vec2>& obstacles_R, const DwaParams& p);

/// obstacles_R: scan points in the robot frame that stay put; target_R: where to go, robot
/// frame; moving: tracked obstacles' predicted points, checked at each moment of a rollout.
Twist dwa_command(const std::vector<Vec2>& obstacles_R, const Vec2& target_R, const DwaParams& p = {},
                  const MovingObstacles& moving = {});

}  // namespace activeslam::nav
