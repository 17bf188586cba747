#include "activeslam/sim/social_force.hpp"

#include <algorithm>
#include <cmath>

namespace activeslam::sim {

bool operator==(const SocialForceParams& a, const SocialForceParams& b) {
  return a.tau_s == b.tau_s && a.person_a_mps2 == b.person_a_mps2 &&
         a.person_b_m == b.person_b_m && a.robot_a_mps2 == b.robot_a_mps2 &&
         a.robot_b_m == b.robot_b_m && a.wall_a_mps2 == b.wall_a_mps2 &&
         a.wall_b_m == b.wall_b_m && a.fov_lambda == b.fov_lambda &&
         a.side_bias == b.side_bias && a.max_speed_factor == b.max_speed_factor &&
         a.waypoint_tolerance_m == b.waypoint_tolerance_m;
}

namespace {
double dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.y * b.y; }
double norm(const Vec2& a) { return std::hypot(a.x, a.y); }
}  // namespace

std::vector<Vec2> waypoint_cycle(const ObstacleSpec& o) {
  std::vector<Vec2> c = o.path;
  if (o.mode == PathMode::kPingPong && o.path.size() > 2)
    for (std::size_t i = o.path.size() - 2; i >= 1; --i) c.push_back(o.path[i]);
  return c;
}

std::size_t first_waypoint(const ObstacleSpec& o) {
  const std::vector<Vec2> c = waypoint_cycle(o);
  const std::size_t m = c.size();
  if (m < 2) return 0;
  // The cycle closes from its last waypoint back to its first (for a ping-pong of two
  // points that is the walk back), as person_position_at's unrolled path does.
  double period = 0.0;
  for (std::size_t k = 0; k < m; ++k) period += distance(c[k], c[(k + 1) % m]);
  if (period <= 0.0) return 0;
  double s = std::fmod(o.start_offset_m, period);
  for (std::size_t k = 0; k < m; ++k) {
    const double seg = distance(c[k], c[(k + 1) % m]);
    if (s <= seg || k + 1 == m) return (k + 1) % m;
    s -= seg;
  }
  return 0;
}

Vec2 social_acceleration(const SocialForceParams& p, const SocialAgent& self,
                         double desired_speed_mps, const Vec2& waypoint,
                         const std::vector<SocialAgent>& others,
                         const std::vector<StaticGap>& statics) {
  Vec2 e{waypoint.x - self.position.x, waypoint.y - self.position.y};
  const double to_go = norm(e);
  e = to_go > 1e-9 ? Vec2{e.x / to_go, e.y / to_go} : Vec2{};
  Vec2 a{(desired_speed_mps * e.x - self.velocity.x) / p.tau_s,
         (desired_speed_mps * e.y - self.velocity.y) / p.tau_s};
  // Whoever stands on its waypoint sees all round, walking or not.
  const bool has_heading = to_go > 1e-9;
  const Vec2 right{e.y, -e.x};

  for (const auto& o : others) {
    const Vec2 d{self.position.x - o.position.x, self.position.y - o.position.y};
    const double dist = norm(d);
    if (dist <= 0.0) continue;  // no direction to be pushed in
    const Vec2 n{d.x / dist, d.y / dist};
    const double A = o.is_robot ? p.robot_a_mps2 : p.person_a_mps2;
    const double B = o.is_robot ? p.robot_b_m : p.person_b_m;
    const double mag = A * std::exp((self.radius_m + o.radius_m - dist) / B);
    const double cos_phi = has_heading ? -dot(e, n) : 1.0;
    const double w = p.fov_lambda + (1.0 - p.fov_lambda) * 0.5 * (1.0 + cos_phi);
    const double side = has_heading ? p.side_bias * std::max(0.0, cos_phi) : 0.0;
    a.x += w * mag * (n.x + side * right.x);
    a.y += w * mag * (n.y + side * right.y);
  }
  for (const auto& s : statics) {
    const double mag = p.wall_a_mps2 * std::exp(-s.distance_m / p.wall_b_m);
    Vec2 f{mag * s.normal.x, mag * s.normal.y};
    // Both jambs of a door push back: at a walking speed of 0.3-0.6 m/s, where the drive is
    // v0 / tau = 0.6-1.2 m/s², their sum stops a person in front of a door of 0.9 m that it
    // fits through with room to spare. A surface off the route only steers.
    const double against = dot(f, e);
    if (s.off_route && has_heading && against < 0.0) f = {f.x - against * e.x, f.y - against * e.y};
    a.x += f.x;
    a.y += f.y;
  }
  return a;
}

Vec2 social_velocity_step(const SocialForceParams& p, const Vec2& velocity,
                          const Vec2& acceleration, double desired_speed_mps, double h_s,
                          const std::vector<StaticGap>& statics) {
  Vec2 v{velocity.x + h_s * acceleration.x, velocity.y + h_s * acceleration.y};
  const double cap = p.max_speed_factor * desired_speed_mps;
  const double speed = norm(v);
  if (speed > cap) v = speed > 0.0 ? Vec2{v.x * cap / speed, v.y * cap / speed} : Vec2{};

  // How far the step may close the gap to each surface without entering its skin.
  auto excess = [&](const StaticGap& s) {
    const double allowed = std::max(0.0, s.distance_m - kSocialWallSkin_m);
    return -h_s * dot(v, s.normal) - allowed;
  };
  // Trimming against one surface can push toward another (a corner): a few passes settle
  // every case but a wedge, where standing still is the safe answer.
  for (int pass = 0; pass < 4; ++pass) {
    bool trimmed = false;
    for (const auto& s : statics) {
      const double x = excess(s);
      if (x <= 0.0) continue;
      v.x += s.normal.x * x / h_s;
      v.y += s.normal.y * x / h_s;
      trimmed = true;
    }
    if (!trimmed) return v;
  }
  for (const auto& s : statics)
    if (excess(s) > 1e-12) return Vec2{};
  return v;
}

}  // namespace activeslam::sim
