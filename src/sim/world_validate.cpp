#include "activeslam/sim/world_validate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "activeslam/common/footprint.hpp"
#include "shapes.hpp"

namespace activeslam::sim {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
std::string fmt(const Vec2& p) { return "[" + fmt(p.x) + ", " + fmt(p.y) + "]"; }

bool finite(const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

bool inside_room(const RoomSpec& room, const Vec2& p, double margin) {
  return p.x - margin >= 0.0 && p.y - margin >= 0.0 && p.x + margin <= room.width_m &&
         p.y + margin <= room.height_m;
}

// The robot must be able to stand at p: inside the room and clear of every static shape.
void check_disc_clear(const WorldSpec& w, const std::vector<detail::StaticShape>& shapes,
                      const Vec2& p, double radius, const std::string& field,
                      const std::string& shown) {
  if (!inside_room(w.room, p, radius))
    throw WorldError(w.source, field,
                     "must lie inside the room [0, " + fmt(w.room.width_m) + "] x [0, " +
                         fmt(w.room.height_m) + "] with the robot's radius " + fmt(radius) +
                         " m to spare, got " + shown);
  b2Transform id;
  id.SetIdentity();
  for (const auto& s : shapes) {
    if (detail::disc_distance(p, radius, s.shape(), id) <= kContactMargin_m)
      throw WorldError(w.source, field,
                       "the robot (radius " + fmt(radius) + " m) would overlap " + s.label +
                           ", got " + shown);
  }
}

}  // namespace

Vec2 person_position_at(const ObstacleSpec& o, double t_s) {
  const auto& path = o.path;
  if (path.size() < 2) return path.empty() ? o.center : path.front();
  std::vector<Vec2> pts = path;
  if (o.mode == PathMode::kLoop) pts.push_back(path.front());
  double length = 0.0;
  for (size_t i = 0; i + 1 < pts.size(); ++i) length += distance(pts[i], pts[i + 1]);
  if (length <= 0.0) return pts.front();
  double s = o.start_offset_m + o.speed_mps * t_s;
  if (o.mode == PathMode::kLoop) {
    s = std::fmod(s, length);
  } else {
    s = std::fmod(s, 2.0 * length);
    if (s > length) s = 2.0 * length - s;
  }
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const double seg = distance(pts[i], pts[i + 1]);
    if (s <= seg || i + 2 == pts.size()) {
      const double f = seg > 0.0 ? std::min(1.0, s / seg) : 0.0;
      return {pts[i].x + f * (pts[i + 1].x - pts[i].x), pts[i].y + f * (pts[i + 1].y - pts[i].y)};
    }
    s -= seg;
  }
  return pts.back();
}

void validate_world(const WorldSpec& w) {
  const std::string& src = w.source;
  auto require = [&](bool ok, const std::string& field, const std::string& problem,
                     const std::string& value) {
    if (!ok) throw WorldError(src, field, problem + ", got " + value);
  };
  require(w.dt_s > 0 && std::isfinite(w.dt_s), "dt_s", "must be > 0", fmt(w.dt_s));
  require(w.substeps >= 1 && w.substeps <= kMaxSubsteps, "substeps",
          "must be in [1, " + fmt(kMaxSubsteps) + "]", fmt(w.substeps));
  require(w.max_steps >= 1, "max_steps", "must be >= 1", fmt(w.max_steps));
  require(w.room.width_m > 0 && w.room.width_m <= kMaxRoomSide_m, "room.width_m",
          "must be in (0, " + fmt(kMaxRoomSide_m) + "]", fmt(w.room.width_m));
  require(w.room.height_m > 0 && w.room.height_m <= kMaxRoomSide_m, "room.height_m",
          "must be in (0, " + fmt(kMaxRoomSide_m) + "]", fmt(w.room.height_m));
  require(w.room.wall_thickness_m > 0, "room.wall_thickness_m", "must be > 0",
          fmt(w.room.wall_thickness_m));
  const auto& rb = w.robot;
  require(rb.radius_m > 0 && rb.radius_m <= kMaxRobotRadius_m, "robot.radius_m",
          "must be in (0, " + fmt(kMaxRobotRadius_m) + "]", fmt(rb.radius_m));
  require(rb.max_speed_mps > 0, "robot.max_speed_mps", "must be > 0", fmt(rb.max_speed_mps));
  require(rb.max_yaw_rate_radps > 0, "robot.max_yaw_rate_radps", "must be > 0",
          fmt(rb.max_yaw_rate_radps));
  // A world without a goal is for explore mode; the goal modes refuse it when they start.
  if (w.has_goal) {
    require(finite(w.goal.position), "goal.position", "must be finite", fmt(w.goal.position));
    require(w.goal.tolerance_m > 0, "goal.tolerance_m", "must be > 0", fmt(w.goal.tolerance_m));
  }
  const auto& l = w.lidar;
  require(l.beams >= 1 && l.beams <= kMaxBeams, "lidar.beams",
          "must be in [1, " + fmt(kMaxBeams) + "]", fmt(l.beams));
  require(l.range_min_m >= 0 && l.range_min_m < l.range_max_m && std::isfinite(l.range_max_m),
          "lidar.range_min_m", "must be >= 0 and < range_max_m (" + fmt(l.range_max_m) + ")",
          fmt(l.range_min_m));
  require(l.noise_std_m >= 0, "lidar.noise_std_m", "must be >= 0", fmt(l.noise_std_m));
  require(l.angle_noise_std_rad >= 0 && std::isfinite(l.angle_noise_std_rad),
          "lidar.angle_noise_std_rad", "must be finite and >= 0", fmt(l.angle_noise_std_rad));
  require(l.dropout_prob >= 0 && l.dropout_prob <= 1, "lidar.dropout_prob", "must be in [0, 1]",
          fmt(l.dropout_prob));
  for (int i = 0; i < 4; ++i)
    require(w.odometry.alpha[i] >= 0 && std::isfinite(w.odometry.alpha[i]),
            "odometry.alpha[" + std::to_string(i) + "]", "must be >= 0",
            fmt(w.odometry.alpha[i]));

  const auto& sf = w.social;
  auto fin = [](double v) { return std::isfinite(v); };
  require(sf.tau_s > 0 && fin(sf.tau_s), "social.tau_s", "must be > 0", fmt(sf.tau_s));
  for (const auto& [a, b, an, bn] :
       {std::tuple{sf.person_a_mps2, sf.person_b_m, "social.person_a_mps2", "social.person_b_m"},
        std::tuple{sf.robot_a_mps2, sf.robot_b_m, "social.robot_a_mps2", "social.robot_b_m"},
        std::tuple{sf.wall_a_mps2, sf.wall_b_m, "social.wall_a_mps2", "social.wall_b_m"}}) {
    require(a >= 0 && fin(a), an, "must be >= 0", fmt(a));
    require(b > 0 && fin(b), bn, "must be > 0", fmt(b));
  }
  require(sf.fov_lambda >= 0 && sf.fov_lambda <= 1, "social.fov_lambda", "must be in [0, 1]",
          fmt(sf.fov_lambda));
  require(sf.side_bias >= 0 && fin(sf.side_bias), "social.side_bias", "must be >= 0",
          fmt(sf.side_bias));
  require(sf.max_speed_factor > 0 && fin(sf.max_speed_factor), "social.max_speed_factor",
          "must be > 0", fmt(sf.max_speed_factor));
  require(sf.waypoint_tolerance_m > 0 && fin(sf.waypoint_tolerance_m),
          "social.waypoint_tolerance_m", "must be > 0", fmt(sf.waypoint_tolerance_m));

  // Geometry: everything must stand inside the room.
  const double slack = w.room.wall_thickness_m;  // walls may run into the room's walls
  for (size_t i = 0; i < w.walls.size(); ++i) {
    const auto& wall = w.walls[i];
    const std::string f = "walls[" + std::to_string(i) + "]";
    for (const Vec2& p : {wall.from, wall.to})
      require(inside_room(w.room, p, -slack), f, "must lie inside the room", fmt(p));
  }
  for (size_t i = 0; i < w.obstacles.size(); ++i) {
    const auto& o = w.obstacles[i];
    const std::string f = "obstacles[" + std::to_string(i) + "]";
    switch (o.type) {
      case ObstacleType::kCylinder:
        require(o.radius_m > 0, f + ".radius_m", "must be > 0", fmt(o.radius_m));
        require(inside_room(w.room, o.center, 0.0), f + ".center", "must lie inside the room",
                fmt(o.center));
        break;
      case ObstacleType::kBox:
        require(o.size_m.x > 0 && o.size_m.y > 0, f + ".size_m", "both sides must be > 0",
                fmt(o.size_m));
        require(inside_room(w.room, o.center, 0.0), f + ".center", "must lie inside the room",
                fmt(o.center));
        break;
      case ObstacleType::kPolygon: {
        const std::string why = detail::check_polygon(o.points);
        std::string shown;
        for (const auto& p : o.points) shown += (shown.empty() ? "" : ", ") + fmt(p);
        require(why.empty(), f + ".points", "polygon " + why, "[" + shown + "]");
        for (size_t k = 0; k < o.points.size(); ++k)
          require(inside_room(w.room, o.points[k], 0.0),
                  f + ".points[" + std::to_string(k) + "]", "must lie inside the room",
                  fmt(o.points[k]));
        break;
      }
      case ObstacleType::kPerson:
        require(o.radius_m > 0, f + ".radius_m", "must be > 0", fmt(o.radius_m));
        require(o.speed_mps >= 0, f + ".speed_mps", "must be >= 0", fmt(o.speed_mps));
        require(!o.path.empty(), f + ".path", "needs at least one point", "[]");
        for (size_t k = 0; k < o.path.size(); ++k)
          require(inside_room(w.room, o.path[k], o.radius_m),
                  f + ".path[" + std::to_string(k) + "]",
                  "must lie inside the room with the person's radius to spare", fmt(o.path[k]));
        break;
    }
  }

  const auto shapes = detail::static_shapes(w);
  const Vec2 start{rb.start.x, rb.start.y};
  require(std::isfinite(rb.start.x) && std::isfinite(rb.start.y) && std::isfinite(rb.start.yaw),
          "robot.start", "must be finite", fmt(start));
  check_disc_clear(w, shapes, start, rb.radius_m, "robot.start",
                   "[" + fmt(rb.start.x) + ", " + fmt(rb.start.y) + ", " + fmt(rb.start.yaw) + "]");
  if (w.has_goal)
    check_disc_clear(w, shapes, w.goal.position, rb.radius_m, "goal.position", fmt(w.goal.position));
  for (size_t i = 0; i < w.obstacles.size(); ++i) {
    const auto& o = w.obstacles[i];
    if (o.type != ObstacleType::kPerson) continue;
    const Vec2 p0 = person_position_at(o, 0.0);
    require(distance(p0, start) > o.radius_m + rb.radius_m,
            "obstacles[" + std::to_string(i) + "].path",
            "the person starts on the robot at " + fmt(start), fmt(p0));
    // A social person is kept out of static shapes from where it stands, not put back out.
    if (o.behavior != PersonBehavior::kSocial) continue;
    b2Transform id;
    id.SetIdentity();
    for (const auto& s : shapes)
      require(detail::disc_distance(p0, o.radius_m, s.shape(), id) > 0.0,
              "obstacles[" + std::to_string(i) + "].start_offset_m",
              "the social person would start overlapping " + s.label + " at " + fmt(p0),
              fmt(o.start_offset_m));
  }
}

}  // namespace activeslam::sim
