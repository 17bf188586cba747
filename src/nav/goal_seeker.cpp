#include "activeslam/nav/goal_seeker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace activeslam::nav {

GoalSeeker::GoalSeeker(const GoalSeekerParams& p) : p_(p) {
  if (!(p.lookahead_m > 0 && p.max_speed_mps > 0 && p.candidate_step_rad > 0))
    throw std::invalid_argument("GoalSeekerParams: lookahead, speed and step must be > 0");
}

namespace {

constexpr double kContactSlack_m = 0.02;

}  // namespace

double GoalSeeker::free_distance(const std::vector<Vec2>& pts, double heading) const {
  const double half_width = p_.robot_radius_m + p_.safety_margin_m;
  const double c = std::cos(heading), s = std::sin(heading);
  double best = p_.lookahead_m;
  for (const Vec2& p : pts) {
    const double along = c * p.x + s * p.y;
    const double lateral = -s * p.x + c * p.y;
    // Only what lies ahead can be driven into.
    if (along <= 0.0 || std::fabs(lateral) > half_width) continue;
    // Already inside the safety margin but beside the path: passing it closer than the
    // margin is allowed, or a robot that drifted near an obstacle could never leave.
    if (std::hypot(along, lateral) < half_width &&
        std::fabs(lateral) > p_.robot_radius_m + kContactSlack_m)
      continue;
    // The robot's front reaches the point when its centre is this far along.
    const double reach =
        along - std::sqrt(std::max(0.0, half_width * half_width - lateral * lateral));
    best = std::min(best, std::max(0.0, reach));
  }
  return best;
}

double GoalSeeker::free_distance(const sensors::LaserScan& scan, const Pose2& X_RL,
                                 double heading) const {
  return free_distance(sensors::scan_points(scan, X_RL), heading);
}

Twist GoalSeeker::command(const Pose2& X_WR, const Vec2& goal, const sensors::LaserScan& scan,
                          const Pose2& X_RL) {
  const Vec2 g = X_WR.inverse().transform(goal);
  const double dist = std::hypot(g.x, g.y);
  const double bearing = std::atan2(g.y, g.x);
  const double need = std::min(dist, p_.lookahead_m);
  // Believed to be there: stop rather than circle a point that odometry drift moved.
  if (dist <= p_.arrived_m) return {};
  const std::vector<Vec2> pts = sensors::scan_points(scan, X_RL);

  // Headings whose corridor is blocked within the stop distance cannot be driven; choosing
  // one would leave the robot standing still in front of an obstacle.
  double best_heading = 0.0, best_cost = std::numeric_limits<double>::infinity();
  double freest_heading = 0.0, freest = -1.0;
  const int n = static_cast<int>(std::floor(kPi / p_.candidate_step_rad));
  for (int k = -n; k <= n; ++k) {
    const double h = k * p_.candidate_step_rad;
    const double f = free_distance(pts, h);
    if (f > freest + 1e-9) {
      freest = f;
      freest_heading = h;
    }
    if (f < p_.stop_distance_m) continue;
    const double blocked = std::max(0.0, need - f) / p_.lookahead_m;
    // Commitment to the last chosen direction: without it, two detours of equal cost (left
    // or right round an obstacle) swap places as the robot turns and it dithers between them.
    const double commit =
        has_last_ ? p_.commitment_weight * std::fabs(wrap_angle(X_WR.yaw + h - last_heading_W_))
                  : 0.0;
    const double cost = std::fabs(wrap_angle(h - bearing)) + p_.clearance_weight * blocked +
                        0.05 * std::fabs(h) + commit;
    if (cost < best_cost) {
      best_cost = cost;
      best_heading = h;
    }
  }
  if (std::isfinite(best_cost)) {
    last_heading_W_ = wrap_angle(X_WR.yaw + best_heading);
    has_last_ = true;
  } else {
    // Boxed in: turn in place toward the most open direction.
    return {0.0, std::copysign(p_.max_yaw_rate_radps, freest_heading == 0.0 ? 1.0 : freest_heading)};
  }
  Twist t;
  t.omega_radps = std::clamp(p_.heading_gain * best_heading, -p_.max_yaw_rate_radps,
                             p_.max_yaw_rate_radps);
  const double ahead = free_distance(pts, 0.0);
  const double room = std::max(0.0, ahead - p_.stop_distance_m);
  // Slow down when far off the chosen heading, when the way is short, and near the goal.
  double v = p_.max_speed_mps * std::clamp(room / 0.6, 0.0, 1.0) *
             std::max(0.0, std::cos(std::min(std::fabs(best_heading), kPi / 2)));
  v = std::min(v, std::max(0.1, dist));
  t.v_mps = std::fabs(best_heading) > kPi / 3 ? 0.0 : v;
  return t;
}

}  // namespace activeslam::nav
