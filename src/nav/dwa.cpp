#include "activeslam/nav/dwa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace activeslam::nav {

namespace {

// How long an arc at speed v is rolled out for, and in how many steps of sim_dt_s.
double arc_horizon_s(const DwaParams& p, double v) {
  return p.min_arc_m > 0 && v > 0 ? std::max(p.horizon_s, p.min_arc_m / v) : p.horizon_s;
}
int arc_steps(const DwaParams& p, double horizon_s) {
  return std::max(1, static_cast<int>(std::lround(horizon_s / p.sim_dt_s)));
}

// One step of sim_dt_s along the arc (v, w), by its midpoint heading.
void advance_on_arc(const DwaParams& p, double v, double w, double& x, double& y, double& th) {
  x += v * p.sim_dt_s * std::cos(th + 0.5 * w * p.sim_dt_s);
  y += v * p.sim_dt_s * std::sin(th + 0.5 * w * p.sim_dt_s);
  th += w * p.sim_dt_s;
}

// The nearest a mover comes over moving_horizon_s to a robot that drives the arc (v, w) for
// `steps` steps, stops short of the first step that would bring it within still_keep_m (see
// still_keep_distance_m) of what stays put, and holds its place from then on. -infinity when a moving arc
// would be held within escape_commit_s: the command is driven that long before the next.
double held_mover_clearance(const std::vector<Vec2>& obs, const MovingObstacles& moving, const DwaParams& p,
                            double still_keep_m, double v, double w, int steps) {
  const int n = std::max(steps, static_cast<int>(std::lround(p.moving_horizon_s / p.sim_dt_s)));
  double x = 0, y = 0, th = 0, nearest = std::numeric_limits<double>::infinity();
  bool held = false;
  for (int k = 0; k < n; ++k) {
    if (!held && k < steps) {
      const double nx = x + v * p.sim_dt_s * std::cos(th + 0.5 * w * p.sim_dt_s);
      const double ny = y + v * p.sim_dt_s * std::sin(th + 0.5 * w * p.sim_dt_s);
      held = held || nearest_distance_m(obs, nx, ny) <= still_keep_m;
      if (!held) x = nx, y = ny, th += w * p.sim_dt_s;
      if (held && v != 0 && k * p.sim_dt_s < p.escape_commit_s - 1e-9) return -std::numeric_limits<double>::infinity();
    }
    const auto& now = moving.points_R[std::min(static_cast<size_t>(k), moving.points_R.size() - 1)];
    nearest = std::min(nearest, nearest_distance_m(now, x, y));
  }
  return nearest;
}

// With moving obstacles every arc may be refused (a person walking at the robot): then each
// arc, up to the escape's limits, is driven only as far as what stays put allows and held
// there, and the one that keeps farthest from the movers over moving_horizon_s drives: a
// sidestep to the corridor's wall and a wait there, never into the wall, and never a freeze
// in the person's path because every way out ends at a wall within the horizon.
Twist escape_command(const std::vector<Vec2>& obs, const Vec2& target, const DwaParams& p,
                     const MovingObstacles& moving, double still_keep_m) {
  const double v_max = p.escape_max_speed_mps > 0 ? p.escape_max_speed_mps : p.max_speed_mps;
  const double w_max = p.escape_max_yaw_rate_radps > 0 ? p.escape_max_yaw_rate_radps : p.max_yaw_rate_radps;
  Twist escape{0.0, target.y >= 0 ? w_max : -w_max};
  double escape_clear = -std::numeric_limits<double>::infinity();
  double escape_score = -std::numeric_limits<double>::infinity();
  const auto search = [&](int iv_from, int iv_to) {
    for (int iv = iv_from; iv <= iv_to; ++iv) {
      if (iv == 0 && !p.allow_stop) continue;
      const double v = iv < 0 ? p.escape_reverse_speed_mps * iv / p.speed_samples : v_max * iv / p.speed_samples;
      const int steps = arc_steps(p, arc_horizon_s(p, std::abs(v)));
      for (int iw = 0; iw < p.yaw_rate_samples; ++iw) {
        const double w = -w_max + 2 * w_max * iw / std::max(1, p.yaw_rate_samples - 1);
        const double clear = held_mover_clearance(obs, moving, p, still_keep_m, v, w, steps);
        // The arc's heading at its end, as the main search scores it.
        double x = 0, y = 0, th = 0;
        for (int k = 0; k < steps; ++k) advance_on_arc(p, v, w, x, y, th);
        const double s = 1.0 - std::abs(wrap_angle(std::atan2(target.y - y, target.x - x) - th)) / kPi;
        if (clear > escape_clear + 1e-9 || (clear > escape_clear - 1e-9 && s > escape_score))
          escape_clear = clear, escape_score = s, escape = {v, w};
      }
    }
  };
  search(0, p.speed_samples);
  // Backing off only where every way forward, and waiting, comes within safety_m of a mover:
  // backing keeps farthest from a person over the horizon almost always, and a robot that backs
  // off whenever it can gives up the ground it must win back (at a door a person walks back and
  // forth through, it never gets through).
  if (p.escape_reverse_speed_mps > 0 && escape_clear < p.robot_radius_m + p.safety_m)
    search(-p.speed_samples, -1);
  return escape;
}

}  // namespace

double still_keep_distance_m(const std::vector<Vec2>& obs, const DwaParams& p) {
  return std::min(p.robot_radius_m + p.safety_m, nearest_distance_m(obs, 0.0, 0.0) - p.keep_slack_m);
}

// hypot, twenty times dearer than a squared distance, is taken only of the points within a
// relative 1e-9 of the nearest squared distance. Both are accurate to about 1e-16, so the point
// whose hypot is least is always among them.
double nearest_distance_m(const std::vector<Vec2>& pts, double x, double y) {
  // Four running minima, so that each comparison need not wait for the one before; the least
  // of them is the least of all (a NaN is passed over by each alike).
  const double inf = std::numeric_limits<double>::infinity();
  double m0 = inf, m1 = inf, m2 = inf, m3 = inf;
  const size_t n = pts.size(), n4 = n - n % 4;
  const auto sq = [&](size_t i) {
    const double dx = pts[i].x - x, dy = pts[i].y - y;
    return dx * dx + dy * dy;
  };
  for (size_t i = 0; i < n4; i += 4) {
    m0 = std::min(m0, sq(i)), m1 = std::min(m1, sq(i + 1));
    m2 = std::min(m2, sq(i + 2)), m3 = std::min(m3, sq(i + 3));
  }
  for (size_t i = n4; i < n; ++i) m0 = std::min(m0, sq(i));
  const double min_sq = std::min(std::min(m0, m1), std::min(m2, m3));
  if (!(min_sq < std::numeric_limits<double>::infinity())) return min_sq;
  const double cut = min_sq * (1 + 1e-9);
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& o : pts) {
    const double dx = o.x - x, dy = o.y - y;
    if (dx * dx + dy * dy <= cut) nearest = std::min(nearest, std::hypot(dx, dy));
  }
  return nearest;
}

Twist dwa_command(const std::vector<Vec2>& obs, const Vec2& target, const DwaParams& p,
                  const MovingObstacles& moving) {
  Twist best{0.0, target.y >= 0 ? p.max_yaw_rate_radps : -p.max_yaw_rate_radps};
  double best_score = -std::numeric_limits<double>::infinity();
  const double moving_extra = p.moving_safety_m - p.safety_m;
  const double keep_m = p.robot_radius_m + p.safety_m, still_keep_m = still_keep_distance_m(obs, p);
  const double start_distance = std::hypot(target.x, target.y);
  const bool wait = p.wait_for_movers && p.allow_stop && !moving.points_R.empty();
  Twist best_stop{0.0, 0.0}, best_progress{0.0, 0.0};
  double best_stop_score = -std::numeric_limits<double>::infinity();
  double best_progress_score = -std::numeric_limits<double>::infinity();
  for (int iv = p.allow_stop ? 0 : 1; iv <= p.speed_samples; ++iv) {
    const double v = p.max_speed_mps * iv / p.speed_samples;
    const double horizon = arc_horizon_s(p, v);
    const int steps = arc_steps(p, horizon);
    for (int iw = 0; iw < p.yaw_rate_samples; ++iw) {
      const double w = -p.max_yaw_rate_radps +
                       2 * p.max_yaw_rate_radps * iw / std::max(1, p.yaw_rate_samples - 1);
      // Standing still waits for something to move; where nothing does, it waits for good.
      if (v == 0.0 && w == 0.0 && moving.points_R.empty()) continue;
      double x = 0, y = 0, th = 0, still_clearance = std::numeric_limits<double>::infinity();
      double mover_clearance = still_clearance;  // less moving_extra
      const auto safe = [&] { return still_clearance > still_keep_m && mover_clearance > keep_m; };
      int k = 0;
      for (; k < steps && safe(); ++k) {
        advance_on_arc(p, v, w, x, y, th);
        still_clearance = std::min(still_clearance, nearest_distance_m(obs, x, y));
        if (!moving.points_R.empty()) {
          const auto& now = moving.points_R[std::min(static_cast<size_t>(k), moving.points_R.size() - 1)];
          // fl(h - c) never decreases with h: the least of them is the least h, less c.
          mover_clearance = std::min(mover_clearance, nearest_distance_m(now, x, y) - moving_extra);
        }
      }
      const int moving_steps = static_cast<int>(std::lround(p.moving_horizon_s / p.sim_dt_s));
      if (!moving.points_R.empty() && safe()) {
        // Straight on from the arc's end, up to what stays put and held there: a robot that
        // crosses a person's path toward a wall waits at the wall, in the person's way.
        double xs = x, ys = y;
        bool held = false;
        for (int m = steps; m < moving_steps && safe(); ++m, ++k) {
          if (!held && v > 0) {
            const double nx = xs + v * p.sim_dt_s * std::cos(th), ny = ys + v * p.sim_dt_s * std::sin(th);
            held = nearest_distance_m(obs, nx, ny) <= still_keep_m;
            if (!held) xs = nx, ys = ny;
          }
          const auto& now = moving.points_R[std::min(static_cast<size_t>(m), moving.points_R.size() - 1)];
          mover_clearance = std::min(mover_clearance, nearest_distance_m(now, xs, ys) - moving_extra);
        }
      }
      const double clearance = std::min(still_clearance, mover_clearance);
      const double heading_error = std::abs(wrap_angle(std::atan2(target.y - y, target.x - x) - th));
      if (!safe()) continue;
      const double score = p.heading_weight * (1.0 - heading_error / kPi) +
                           p.clearance_weight * std::min(1.0, clearance - p.robot_radius_m) +
                           p.speed_weight * v / p.max_speed_mps;
      if (score > best_score) best_score = score, best = {v, w};
      if (wait) {
        const double progress = start_distance - std::hypot(target.x - x, target.y - y);
        if (v == 0.0 && score > best_stop_score) best_stop_score = score, best_stop = {v, w};
        if (v > 0.0 && progress >= p.wait_min_progress * v * horizon && score > best_progress_score)
          best_progress_score = score, best_progress = {v, w};
      }
    }
  }
  if (best_score == -std::numeric_limits<double>::infinity() && !moving.points_R.empty())
    return escape_command(obs, target, p, moving, still_keep_m);
  // With people about, an arc that gains little on the target is wandering (round and round
  // a door a person walks through): the best of the arcs that do gain, or waiting where it
  // stands (or turning there), whichever scores higher, lets them pass.
  if (wait && best.v_mps > 0.0 && best_progress_score < best_score) {
    if (best_stop_score > best_progress_score) return best_stop;
    if (best_progress_score > -std::numeric_limits<double>::infinity()) return best_progress;
  }
  return best;
}

}  // namespace activeslam::nav
