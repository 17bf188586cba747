#include "activeslam/nav/dwa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace activeslam::nav {

Twist dwa_command(const std::vector<Vec2>& obs, const Vec2& target, const DwaParams& p) {
  Twist best{0.0, target.y >= 0 ? p.max_yaw_rate_radps : -p.max_yaw_rate_radps};
  double best_score = -std::numeric_limits<double>::infinity();
  for (int iv = 1; iv <= p.speed_samples; ++iv) {
    const double v = p.max_speed_mps * iv / p.speed_samples;
    const double horizon = p.min_arc_m > 0 ? std::max(p.horizon_s, p.min_arc_m / v) : p.horizon_s;
    const int steps = std::max(1, static_cast<int>(std::lround(horizon / p.sim_dt_s)));
    for (int iw = 0; iw < p.yaw_rate_samples; ++iw) {
      const double w = -p.max_yaw_rate_radps +
                       2 * p.max_yaw_rate_radps * iw / std::max(1, p.yaw_rate_samples - 1);
      double x = 0, y = 0, th = 0, clearance = std::numeric_limits<double>::infinity();
      for (int k = 0; k < steps && clearance > p.robot_radius_m + p.safety_m; ++k) {
        x += v * p.sim_dt_s * std::cos(th + 0.5 * w * p.sim_dt_s);
        y += v * p.sim_dt_s * std::sin(th + 0.5 * w * p.sim_dt_s);
        th += w * p.sim_dt_s;
        for (const auto& o : obs) clearance = std::min(clearance, std::hypot(o.x - x, o.y - y));
      }
      if (clearance <= p.robot_radius_m + p.safety_m) continue;
      const double heading_error = std::abs(wrap_angle(std::atan2(target.y - y, target.x - x) - th));
      const double score = p.heading_weight * (1.0 - heading_error / kPi) +
                           p.clearance_weight * std::min(1.0, clearance - p.robot_radius_m) +
                           p.speed_weight * v / p.max_speed_mps;
      if (score > best_score) best_score = score, best = {v, w};
    }
  }
  return best;
}

}  // namespace activeslam::nav
