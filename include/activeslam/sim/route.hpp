#pragma once
// Driving the simulated robot along a route of waypoints on its true pose: a dataset
// generator (activeslam_simlog), not navigation. Pure pursuit (Coulter 1992) on the polyline
// from the start through the waypoints; the robot turns in place when the carrot is far off
// its heading.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sim/simulator.hpp"

namespace activeslam::sim {

/// The route follower's settings; the optional keys of a route file beside `waypoints`.
struct RouteFollowerParams {
  double speed_mps = 0.4;               ///< forward speed on straight stretches
  double lookahead_m = 0.4;             ///< pure pursuit: the carrot this far along the route
  double max_yaw_rate_radps = 1.0;      ///< turn rate limit
  double turn_in_place_rad = 0.8;       ///< carrot farther off the heading: turn on the spot
  double waypoint_tolerance_m = 0.15;   ///< a waypoint counts as reached this close
  double waypoint_timeout_s = 120.0;    ///< a waypoint not reached this long after the previous
                                        ///< one is an error
};

struct Route {
  std::string source;                   ///< file it was read from, or "--route" when inline
  std::vector<Vec2> waypoints;          ///< world frame, m; at least one
  RouteFollowerParams follower;
};

/// Reads a route: a YAML file with `waypoints: [[x, y], ...]` and optionally the
/// RouteFollowerParams keys, or, when `arg` is not a file and starts with '[', the waypoints
/// inline in YAML flow form ("[[1, 1], [5, 1]]"). Strict: an unknown key, a missing or
/// malformed waypoint or a non-positive setting is a ConfigError naming the file, line, field
/// and value.
Route load_route(const std::string& arg);

/// Pure pursuit on the true pose, one command per control step.
class RouteFollower {
 public:
  /// `start` is the robot's position when the route begins (the polyline's first vertex).
  RouteFollower(const Route& route, const Vec2& start);

  /// The command for the robot at X_WR; advances past the waypoints within tolerance first.
  VelocityCommand command(const Pose2& X_WR);
  bool done() const { return next_ >= route_.waypoints.size(); }
  /// Index of the waypoint being driven to (== waypoints.size() once done).
  std::size_t next_waypoint() const { return next_; }

 private:
  Route route_;
  Vec2 from_;                           // the previous waypoint (or the start)
  std::size_t next_ = 0;
};

/// Drives `sim` from its current state along `route`, calling `on_step` after every control
/// step (the simulator holds that step's scan, odometry and ground truth), and returns once
/// the last waypoint is reached. Reaching the world's goal does not end the drive; its
/// max_steps does (an error), so the caller sets it to cover the route. Throws std::runtime_error naming the
/// route file and waypoint when the robot collides or does not reach a waypoint within
/// waypoint_timeout_s. Returns the number of control steps driven.
int drive_route(Simulator& sim, const Route& route, const std::function<void()>& on_step);

}  // namespace activeslam::sim
