#include "activeslam/sim/world_io.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <algorithm>
#include <sstream>

#include "activeslam/sim/world_validate.hpp"
#include "../common/yaml_reader.hpp"

#ifndef ACTIVESLAM_WORLDS_DIR
#define ACTIVESLAM_WORLDS_DIR "worlds"
#endif

namespace activeslam::sim {

const char* to_string(ObstacleType t) {
  switch (t) {
    case ObstacleType::kCylinder: return "cylinder";
    case ObstacleType::kBox: return "box";
    case ObstacleType::kPolygon: return "polygon";
    case ObstacleType::kPerson: return "person";
  }
  return "?";
}

const char* to_string(PathMode m) { return m == PathMode::kLoop ? "loop" : "pingpong"; }

WorldError::WorldError(const std::string& file, const std::string& field,
                       const std::string& problem)
    : ConfigError(file, field, problem) {}

namespace {

using common::MapReader;

void read_room(MapReader r, RoomSpec& room) {
  r.expect_keys({"width_m", "height_m", "wall_thickness_m"});
  room.width_m = r.positive("width_m");
  room.height_m = r.positive("height_m");
  // Box2D works in single precision: centimetres stop being exact beyond a few km.
  for (const char* k : {"width_m", "height_m"})
    if (r.number(k) > kMaxRoomSide_m)
      r.fail(r.field(k), "must be <= " + std::to_string(static_cast<int>(kMaxRoomSide_m)), r.get(k));
  room.wall_thickness_m = r.positive("wall_thickness_m", room.wall_thickness_m);
}

void read_robot(MapReader r, RobotSpec& robot) {
  r.expect_keys({"model", "start", "radius_m", "mass_kg", "max_speed_mps", "max_yaw_rate_radps",
                 "max_accel_mps2", "max_yaw_accel_radps2"});
  robot.model = r.string("model", robot.model);
  if (robot.model != "turtlebot2")
    r.fail(r.field("model"), "unknown robot model (known: turtlebot2)", r.get("model"));
  robot.start = r.pose("start");
  robot.radius_m = r.positive("radius_m", robot.radius_m);
  robot.mass_kg = r.positive("mass_kg", robot.mass_kg);
  robot.max_speed_mps = r.positive("max_speed_mps", robot.max_speed_mps);
  robot.max_yaw_rate_radps = r.positive("max_yaw_rate_radps", robot.max_yaw_rate_radps);
  robot.max_accel_mps2 = r.non_negative("max_accel_mps2", robot.max_accel_mps2);
  robot.max_yaw_accel_radps2 = r.non_negative("max_yaw_accel_radps2", robot.max_yaw_accel_radps2);
}

void read_lidar(MapReader r, sensors::LidarParams& l) {
  r.expect_keys({"beams", "range_min_m", "range_max_m", "noise_std_m", "angle_noise_std_rad",
                 "dropout_prob", "mount"});
  l.beams = r.integer("beams", l.beams, 1, kMaxBeams);
  l.range_min_m = r.non_negative("range_min_m", l.range_min_m);
  l.range_max_m = r.positive("range_max_m", l.range_max_m);
  if (l.range_min_m >= l.range_max_m)
    r.fail(r.field("range_min_m"),
           "must be < range_max_m (" + std::to_string(l.range_max_m) + ")",
           r.has("range_min_m") ? r.get("range_min_m") : r.get("range_max_m"));
  l.noise_std_m = r.non_negative("noise_std_m", l.noise_std_m);
  l.angle_noise_std_rad = r.non_negative("angle_noise_std_rad", l.angle_noise_std_rad);
  l.dropout_prob = r.non_negative("dropout_prob", l.dropout_prob);
  if (l.dropout_prob > 1.0) r.fail(r.field("dropout_prob"), "must be <= 1", r.get("dropout_prob"));
  l.X_RL = r.pose("mount", l.X_RL);
}

void read_odometry(MapReader r, sensors::OdometryParams& o) {
  r.expect_keys({"alpha"});
  const auto a = r.numbers(r.get("alpha"), r.field("alpha"), 4);
  for (int i = 0; i < 4; ++i) {
    if (a[i] < 0.0)
      r.fail(r.field("alpha") + "[" + std::to_string(i) + "]", "must be >= 0", r.get("alpha")[i]);
    o.alpha[i] = a[i];
  }
}

ObstacleSpec read_obstacle(MapReader r) {
  ObstacleSpec o;
  const std::string type = r.string("type");
  if (type == "cylinder") {
    r.expect_keys({"type", "center", "radius_m"});
    o.type = ObstacleType::kCylinder;
    o.center = r.vec2("center");
    o.radius_m = r.positive("radius_m");
  } else if (type == "box") {
    r.expect_keys({"type", "center", "size_m", "yaw_rad"});
    o.type = ObstacleType::kBox;
    o.center = r.vec2("center");
    o.size_m = r.vec2("size_m");
    if (!(o.size_m.x > 0 && o.size_m.y > 0))
      r.fail(r.field("size_m"), "both sides must be > 0", r.get("size_m"));
    o.yaw_rad = r.number("yaw_rad", 0.0);
  } else if (type == "polygon") {
    r.expect_keys({"type", "points"});
    o.type = ObstacleType::kPolygon;
    o.points = r.points("points", 3);
  } else if (type == "person") {
    r.expect_keys({"type", "radius_m", "speed_mps", "path", "mode", "start_offset_m", "behavior"});
    o.type = ObstacleType::kPerson;
    o.radius_m = r.positive("radius_m", o.radius_m);
    o.speed_mps = r.non_negative("speed_mps", o.speed_mps);
    o.path = r.points("path", 1);
    const std::string mode = r.string("mode", "pingpong");
    if (mode == "pingpong") o.mode = PathMode::kPingPong;
    else if (mode == "loop") o.mode = PathMode::kLoop;
    else r.fail(r.field("mode"), "expected 'pingpong' or 'loop'", r.get("mode"));
    o.start_offset_m = r.non_negative("start_offset_m", 0.0);
    if (r.has("behavior")) {
      try {
        o.behavior = parse_person_behavior(r.string("behavior"));
      } catch (const std::invalid_argument&) {
        r.fail(r.field("behavior"), "expected " + common::enum_choices(kPersonBehaviorNames),
               r.get("behavior"));
      }
    }
    o.center = o.path.front();
  } else {
    r.fail(r.field("type"), "unknown obstacle type (known: cylinder, box, polygon, person)",
           r.get("type"));
  }
  return o;
}

void read_social(MapReader r, SocialForceParams& p) {
  r.expect_keys({"tau_s", "person_a_mps2", "person_b_m", "robot_a_mps2", "robot_b_m",
                 "wall_a_mps2", "wall_b_m", "fov_lambda", "side_bias", "max_speed_factor",
                 "waypoint_tolerance_m"});
  p.tau_s = r.positive("tau_s", p.tau_s);
  p.person_a_mps2 = r.non_negative("person_a_mps2", p.person_a_mps2);
  p.person_b_m = r.positive("person_b_m", p.person_b_m);
  p.robot_a_mps2 = r.non_negative("robot_a_mps2", p.robot_a_mps2);
  p.robot_b_m = r.positive("robot_b_m", p.robot_b_m);
  p.wall_a_mps2 = r.non_negative("wall_a_mps2", p.wall_a_mps2);
  p.wall_b_m = r.positive("wall_b_m", p.wall_b_m);
  p.fov_lambda = r.non_negative("fov_lambda", p.fov_lambda);
  if (p.fov_lambda > 1.0) r.fail(r.field("fov_lambda"), "must be <= 1", r.get("fov_lambda"));
  p.side_bias = r.non_negative("side_bias", p.side_bias);
  p.max_speed_factor = r.positive("max_speed_factor", p.max_speed_factor);
  p.waypoint_tolerance_m = r.positive("waypoint_tolerance_m", p.waypoint_tolerance_m);
}

}  // namespace

namespace {
WorldSpec parse_world(const std::string& yaml_text, const std::string& source);
}

WorldSpec parse_world_yaml(const std::string& yaml_text, const std::string& source) {
  try {
    return parse_world(yaml_text, source);
  } catch (const WorldError&) {
    throw;
  } catch (const ConfigError& e) {
    throw WorldError(e);  // the reader's errors, as the world's
  }
}

namespace {
WorldSpec parse_world(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw WorldError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                         std::to_string(e.mark.column + 1),
                     "", "malformed YAML: " + e.msg);
  }
  if (!root || root.IsNull()) throw WorldError(source, "", "the file is empty");
  MapReader r(root, "", source);
  r.expect_keys({"name", "description", "dt_s", "substeps", "max_steps", "room", "walls", "robot",
                 "goal", "lidar", "odometry", "obstacles", "social"});

  WorldSpec w;
  w.source = source;
  w.name = r.string("name");
  w.description = r.string("description", "");
  w.dt_s = r.positive("dt_s", w.dt_s);
  w.substeps = r.integer("substeps", w.substeps, 1, kMaxSubsteps);
  w.max_steps = r.integer("max_steps", w.max_steps, 1, std::numeric_limits<int>::max());
  read_room(r.map("room"), w.room);
  if (r.has("walls")) {
    YAML::Node walls = r.get("walls");
    if (!walls.IsSequence()) r.fail("walls", "expected a list of walls", walls);
    for (size_t i = 0; i < walls.size(); ++i) {
      MapReader wr(walls[i], "walls[" + std::to_string(i) + "]", source);
      wr.expect_keys({"from", "to", "thickness_m"});
      WallSpec ws;
      ws.from = wr.vec2("from");
      ws.to = wr.vec2("to");
      ws.thickness_m = wr.positive("thickness_m", ws.thickness_m);
      if (distance(ws.from, ws.to) <= 0.0)
        wr.fail(wr.field("to"), "must differ from 'from' (zero-length wall)", wr.get("to"));
      w.walls.push_back(ws);
    }
  }
  read_robot(r.map("robot"), w.robot);
  w.has_goal = r.has("goal");
  if (w.has_goal) {
    MapReader g = r.map("goal");
    g.expect_keys({"position", "tolerance_m"});
    w.goal.position = g.vec2("position");
    w.goal.tolerance_m = g.positive("tolerance_m", w.goal.tolerance_m);
  }
  if (r.has("lidar")) read_lidar(r.map("lidar"), w.lidar);
  if (r.has("odometry")) read_odometry(r.map("odometry"), w.odometry);
  if (r.has("obstacles")) {
    YAML::Node obs = r.get("obstacles");
    if (!obs.IsSequence()) r.fail("obstacles", "expected a list of obstacles", obs);
    for (size_t i = 0; i < obs.size(); ++i)
      w.obstacles.push_back(
          read_obstacle(MapReader(obs[i], "obstacles[" + std::to_string(i) + "]", source)));
  }
  if (r.has("social")) read_social(r.map("social"), w.social);
  return w;
}
}  // namespace

WorldSpec load_world_file(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw WorldError(path, "", "is a directory, not a world file");
  std::ifstream in(path);
  if (!in) throw WorldError(path, "", "cannot open the world file");
  std::stringstream ss;
  ss << in.rdbuf();
  WorldSpec w = parse_world_yaml(ss.str(), path);
  validate_world(w);
  return w;
}

namespace {
void emit_vec2(YAML::Emitter& e, const Vec2& v) {
  e << YAML::Flow << YAML::BeginSeq << v.x << v.y << YAML::EndSeq;
}
void emit_points(YAML::Emitter& e, const std::vector<Vec2>& pts) {
  e << YAML::Flow << YAML::BeginSeq;
  for (const auto& p : pts) emit_vec2(e, p);
  e << YAML::EndSeq;
}
}  // namespace

std::string world_to_yaml(const WorldSpec& w) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << w.name;
  e << YAML::Key << "description" << YAML::Value << w.description;
  e << YAML::Key << "dt_s" << YAML::Value << w.dt_s;
  e << YAML::Key << "substeps" << YAML::Value << w.substeps;
  e << YAML::Key << "max_steps" << YAML::Value << w.max_steps;
  e << YAML::Key << "room" << YAML::Value << YAML::Flow << YAML::BeginMap
    << YAML::Key << "width_m" << YAML::Value << w.room.width_m
    << YAML::Key << "height_m" << YAML::Value << w.room.height_m
    << YAML::Key << "wall_thickness_m" << YAML::Value << w.room.wall_thickness_m << YAML::EndMap;
  if (!w.walls.empty()) {
    e << YAML::Key << "walls" << YAML::Value << YAML::BeginSeq;
    for (const auto& wall : w.walls) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "from" << YAML::Value;
      emit_vec2(e, wall.from);
      e << YAML::Key << "to" << YAML::Value;
      emit_vec2(e, wall.to);
      e << YAML::Key << "thickness_m" << YAML::Value << wall.thickness_m << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  const auto& rb = w.robot;
  e << YAML::Key << "robot" << YAML::Value << YAML::Flow << YAML::BeginMap
    << YAML::Key << "model" << YAML::Value << rb.model << YAML::Key << "start" << YAML::Value
    << YAML::Flow << YAML::BeginSeq << rb.start.x << rb.start.y << rb.start.yaw << YAML::EndSeq
    << YAML::Key << "radius_m" << YAML::Value << rb.radius_m
    << YAML::Key << "mass_kg" << YAML::Value << rb.mass_kg
    << YAML::Key << "max_speed_mps" << YAML::Value << rb.max_speed_mps
    << YAML::Key << "max_yaw_rate_radps" << YAML::Value << rb.max_yaw_rate_radps
    << YAML::Key << "max_accel_mps2" << YAML::Value << rb.max_accel_mps2
    << YAML::Key << "max_yaw_accel_radps2" << YAML::Value << rb.max_yaw_accel_radps2
    << YAML::EndMap;
  if (w.has_goal) {
    e << YAML::Key << "goal" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "position" << YAML::Value;
    emit_vec2(e, w.goal.position);
    e << YAML::Key << "tolerance_m" << YAML::Value << w.goal.tolerance_m << YAML::EndMap;
  }
  const auto& l = w.lidar;
  e << YAML::Key << "lidar" << YAML::Value << YAML::Flow << YAML::BeginMap
    << YAML::Key << "beams" << YAML::Value << l.beams
    << YAML::Key << "range_min_m" << YAML::Value << l.range_min_m
    << YAML::Key << "range_max_m" << YAML::Value << l.range_max_m
    << YAML::Key << "noise_std_m" << YAML::Value << l.noise_std_m;
  if (l.angle_noise_std_rad > 0.0)  // absent means 0: worlds without it are written as read
    e << YAML::Key << "angle_noise_std_rad" << YAML::Value << l.angle_noise_std_rad;
  e << YAML::Key << "dropout_prob" << YAML::Value << l.dropout_prob
    << YAML::Key << "mount" << YAML::Value << YAML::Flow << YAML::BeginSeq << l.X_RL.x
    << l.X_RL.y << l.X_RL.yaw << YAML::EndSeq << YAML::EndMap;
  e << YAML::Key << "odometry" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
    << "alpha" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double a : w.odometry.alpha) e << a;
  e << YAML::EndSeq << YAML::EndMap;
  if (!w.obstacles.empty()) {
    e << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
    for (const auto& o : w.obstacles) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "type" << YAML::Value << to_string(o.type);
      switch (o.type) {
        case ObstacleType::kCylinder:
          e << YAML::Key << "center" << YAML::Value;
          emit_vec2(e, o.center);
          e << YAML::Key << "radius_m" << YAML::Value << o.radius_m;
          break;
        case ObstacleType::kBox:
          e << YAML::Key << "center" << YAML::Value;
          emit_vec2(e, o.center);
          e << YAML::Key << "size_m" << YAML::Value;
          emit_vec2(e, o.size_m);
          e << YAML::Key << "yaw_rad" << YAML::Value << o.yaw_rad;
          break;
        case ObstacleType::kPolygon:
          e << YAML::Key << "points" << YAML::Value;
          emit_points(e, o.points);
          break;
        case ObstacleType::kPerson:
          e << YAML::Key << "radius_m" << YAML::Value << o.radius_m << YAML::Key << "speed_mps"
            << YAML::Value << o.speed_mps << YAML::Key << "path" << YAML::Value;
          emit_points(e, o.path);
          e << YAML::Key << "mode" << YAML::Value << to_string(o.mode) << YAML::Key
            << "start_offset_m" << YAML::Value << o.start_offset_m;
          // Only when not the default: a world of blind people writes no key it does not use.
          if (o.behavior != PersonBehavior::kBlind)
            e << YAML::Key << "behavior" << YAML::Value << to_string(o.behavior);
          break;
      }
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  const bool any_social = std::any_of(w.obstacles.begin(), w.obstacles.end(), [](const auto& o) {
    return o.type == ObstacleType::kPerson && o.behavior == PersonBehavior::kSocial;
  });
  if (any_social || w.social != SocialForceParams{}) {
    const auto& s = w.social;
    e << YAML::Key << "social" << YAML::Value << YAML::Flow << YAML::BeginMap
      << YAML::Key << "tau_s" << YAML::Value << s.tau_s
      << YAML::Key << "person_a_mps2" << YAML::Value << s.person_a_mps2
      << YAML::Key << "person_b_m" << YAML::Value << s.person_b_m
      << YAML::Key << "robot_a_mps2" << YAML::Value << s.robot_a_mps2
      << YAML::Key << "robot_b_m" << YAML::Value << s.robot_b_m
      << YAML::Key << "wall_a_mps2" << YAML::Value << s.wall_a_mps2
      << YAML::Key << "wall_b_m" << YAML::Value << s.wall_b_m
      << YAML::Key << "fov_lambda" << YAML::Value << s.fov_lambda
      << YAML::Key << "side_bias" << YAML::Value << s.side_bias
      << YAML::Key << "max_speed_factor" << YAML::Value << s.max_speed_factor
      << YAML::Key << "waypoint_tolerance_m" << YAML::Value << s.waypoint_tolerance_m
      << YAML::EndMap;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string resolve_world_path(const std::string& arg) {
  namespace fs = std::filesystem;
  if (fs::exists(arg)) return arg;
  const bool bare = arg.find('/') == std::string::npos;
  if (bare) {
    const char* env = std::getenv("ACTIVESLAM_WORLDS_DIR");
    const std::string dir = env && *env ? env : ACTIVESLAM_WORLDS_DIR;
    for (const std::string& cand : {arg, arg + ".yaml"}) {
      const fs::path p = fs::path(dir) / cand;
      if (fs::exists(p)) return p.string();
    }
    throw WorldError(arg, "", "no such world file here or in " + dir);
  }
  throw WorldError(arg, "", "no such world file");
}

}  // namespace activeslam::sim
