#include "activeslam/sim/route.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "../common/yaml_reader.hpp"

namespace activeslam::sim {

namespace {

std::string show_point(const Vec2& p) {
  std::ostringstream s;
  s << "(" << p.x << ", " << p.y << ")";
  return s.str();
}

std::vector<Vec2> read_waypoints(const YAML::Node& n, const std::string& field,
                                 const std::string& file) {
  const common::MapReader dummy(YAML::Load("{}"), "", file);
  if (!n.IsSequence() || n.size() == 0) dummy.fail(field, "expected a list of [x, y] waypoints", n);
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(dummy.vec2(n[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace

Route load_route(const std::string& arg) {
  namespace fs = std::filesystem;
  Route route;
  if (!fs::exists(arg) && !arg.empty() && arg.front() == '[') {
    route.source = "--route";
    const YAML::Node n = common::parse_yaml(arg, route.source);
    route.waypoints = read_waypoints(n, "waypoints", route.source);
    return route;
  }
  route.source = arg;
  if (!fs::exists(arg)) throw ConfigError(arg, "", "no such route file");
  if (fs::is_directory(arg)) throw ConfigError(arg, "", "is a directory, not a route file");
  std::ifstream in(arg);
  if (!in) throw ConfigError(arg, "", "cannot open the route file");
  std::stringstream text;
  text << in.rdbuf();
  const YAML::Node root = common::parse_yaml(text.str(), arg);
  common::MapReader r(root, "", route.source);
  r.expect_keys({"description", "waypoints", "speed_mps", "lookahead_m", "max_yaw_rate_radps",
                 "turn_in_place_rad", "waypoint_tolerance_m", "waypoint_timeout_s"});
  r.string("description", "");
  route.waypoints = read_waypoints(r.get("waypoints"), "waypoints", route.source);
  auto& f = route.follower;
  f.speed_mps = r.positive("speed_mps", f.speed_mps);
  f.lookahead_m = r.positive("lookahead_m", f.lookahead_m);
  f.max_yaw_rate_radps = r.positive("max_yaw_rate_radps", f.max_yaw_rate_radps);
  f.turn_in_place_rad = r.positive("turn_in_place_rad", f.turn_in_place_rad);
  f.waypoint_tolerance_m = r.positive("waypoint_tolerance_m", f.waypoint_tolerance_m);
  f.waypoint_timeout_s = r.positive("waypoint_timeout_s", f.waypoint_timeout_s);
  return route;
}

RouteFollower::RouteFollower(const Route& route, const Vec2& start)
    : route_(route), from_(start) {
  if (route_.waypoints.empty()) throw std::invalid_argument(route_.source + ": a route needs a waypoint");
}

VelocityCommand RouteFollower::command(const Pose2& X_WR) {
  const auto& f = route_.follower;
  const Vec2 p{X_WR.x, X_WR.y};
  while (!done() && std::hypot(route_.waypoints[next_].x - p.x,
                               route_.waypoints[next_].y - p.y) <= f.waypoint_tolerance_m) {
    from_ = route_.waypoints[next_];
    ++next_;
  }
  if (done()) return {};
  // The carrot: the robot's projection on the current leg, lookahead_m further along it,
  // never beyond the waypoint.
  const Vec2 a = from_, b = route_.waypoints[next_];
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  Vec2 carrot = b;
  if (len > 1e-9) {
    const double s = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len, 0.0, len);
    const double t = std::min(len, s + f.lookahead_m) / len;
    carrot = {a.x + t * dx, a.y + t * dy};
  }
  const double cx = carrot.x - p.x, cy = carrot.y - p.y;
  const double dist = std::hypot(cx, cy);
  const double alpha = wrap_angle(std::atan2(cy, cx) - X_WR.yaw);
  VelocityCommand cmd;
  if (std::fabs(alpha) > f.turn_in_place_rad) {
    cmd.omega_radps = std::copysign(f.max_yaw_rate_radps, alpha);
    return cmd;
  }
  // Pure pursuit: the arc through the carrot, curvature 2 sin(alpha) / distance; slower
  // where the turn rate limit would otherwise leave the arc.
  const double kappa = 2.0 * std::sin(alpha) / std::max(dist, 1e-3);
  cmd.v_mps = f.speed_mps;
  cmd.omega_radps = cmd.v_mps * kappa;
  if (std::fabs(cmd.omega_radps) > f.max_yaw_rate_radps) {
    cmd.omega_radps = std::copysign(f.max_yaw_rate_radps, cmd.omega_radps);
    cmd.v_mps = std::fabs(cmd.omega_radps / kappa);
  }
  return cmd;
}

int drive_route(Simulator& sim, const Route& route, const std::function<void()>& on_step) {
  sim.set_goal_ends_episode(false);
  const Pose2 start = sim.ground_truth().X_WR;
  RouteFollower follower(route, {start.x, start.y});
  const double dt = sim.world().dt_s;
  const int timeout_steps =
      static_cast<int>(std::ceil(route.follower.waypoint_timeout_s / dt));
  auto where = [&](std::size_t i) {
    return route.source + ": waypoints[" + std::to_string(i) + "] " +
           show_point(route.waypoints[i]);
  };
  int steps = 0, since_waypoint = 0;
  std::size_t last_next = 0;
  for (;;) {
    const VelocityCommand cmd = follower.command(sim.ground_truth().X_WR);
    if (follower.next_waypoint() != last_next) {
      last_next = follower.next_waypoint();
      since_waypoint = 0;
    }
    if (follower.done()) return steps;
    if (since_waypoint >= timeout_steps)
      throw std::runtime_error(where(last_next) + ": not reached within " +
                               std::to_string(route.follower.waypoint_timeout_s) + " s");
    const StepResult& r = sim.step(cmd);
    ++steps;
    ++since_waypoint;
    if (r.outcome == Outcome::kCollision)
      throw std::runtime_error(where(last_next) + ": the robot hits " + r.collided_with +
                               " on the way there, at step " + std::to_string(r.step));
    if (r.outcome == Outcome::kTimeout)
      throw std::runtime_error(where(last_next) + ": the world's max_steps (" +
                               std::to_string(sim.world().max_steps) + ") ran out on the way");
    on_step();
  }
}

}  // namespace activeslam::sim
