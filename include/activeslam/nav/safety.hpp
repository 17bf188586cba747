#pragma once
// The last word before a velocity reaches the motors, whatever the planner asked for:
// no forward (or backward) motion toward an obstacle within the stop distance, velocity
// and acceleration limits. Plain structs: the robot binary feeds it scan points and the
// planner's wish, and sends what it returns.

#include <optional>
#include <string>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/nav/goal_seeker.hpp"

namespace activeslam::nav {

struct SafetyParams {
  double max_v_mps = 0.4;          ///< |v| limit (the paper's top speed)
  double max_omega_radps = 1.0;    ///< |omega| limit
  double max_accel_mps2 = 1.0;     ///< |dv/dt| limit when speeding up or slowing down
  double max_alpha_radps2 = 3.0;   ///< |domega/dt| limit
  double robot_radius_m = 0.177;   ///< Turtlebot2 (Kobuki) footprint
  double stop_distance_m = 0.15;   ///< no motion toward an obstacle this close to the footprint
};

struct SafetyResult {
  Twist twist;          ///< what may be sent
  bool stopped = false; ///< the stop distance cut the linear velocity
  std::string reason;   ///< why it differs from the wish; empty when it does not
};

class SafetyFilter {
 public:
  /// Throws std::invalid_argument for a non-positive limit or a negative distance.
  explicit SafetyFilter(const SafetyParams& p = {});

  /// `points_R`: obstacle returns in the robot frame (the latest scan); `dt_s`: time since
  /// the previous command. A non-finite wish is refused (zero, with the reason). Stopping
  /// for an obstacle is immediate: the deceleration limit does not delay it.
  SafetyResult filter(const Twist& wish, const std::vector<Vec2>& points_R, double dt_s);

  /// For a scan that arrives between commands: when the last command drives toward a point
  /// inside the stop distance, the stop to send now (v = 0, the turn kept); else nothing.
  std::optional<SafetyResult> stop_now(const std::vector<Vec2>& points_R);

  /// The distance the robot can drive straight ahead (sign +1) or back (-1) before its
  /// footprint comes within stop_distance_m of a point; +inf when nothing is in the way.
  double free_run_m(const std::vector<Vec2>& points_R, int sign) const;

  /// After a stop from elsewhere (watchdog): the robot stands.
  void reset(const Twist& current = {}) { last_ = current; }
  const Twist& last() const { return last_; }

 private:
  SafetyParams p_;
  Twist last_;
};

}  // namespace activeslam::nav
