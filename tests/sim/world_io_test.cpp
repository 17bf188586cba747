// World files: every kind of bad input gets an error naming the file, field and value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "activeslam/sim/simulator.hpp"
#include "activeslam/sim/world_io.hpp"
#include "activeslam/sim/world_validate.hpp"

namespace activeslam::sim {
namespace {

const std::string kGood = R"(name: t
description: test world
dt_s: 0.2
max_steps: 500
room: {width_m: 6.0, height_m: 6.0, wall_thickness_m: 0.1}
walls:
  - {from: [3.0, 0.0], to: [3.0, 2.0], thickness_m: 0.1}
robot: {model: turtlebot2, start: [0.8, 0.8, 0.785]}
goal: {position: [5.2, 5.2], tolerance_m: 0.3}
lidar: {beams: 360, range_min_m: 0.15, range_max_m: 12.0, noise_std_m: 0.01}
odometry: {alpha: [0.05, 0.01, 0.05, 0.01]}
obstacles:
  - {type: cylinder, center: [2.0, 2.5], radius_m: 0.25}
  - {type: box, center: [4.0, 3.0], size_m: [0.5, 0.5], yaw_rad: 0.0}
  - {type: polygon, points: [[1.0, 4.0], [1.5, 4.0], [1.2, 4.6]]}
  - {type: person, radius_m: 0.25, speed_mps: 0.8, path: [[1.0, 3.0], [5.0, 3.0]], mode: pingpong}
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << "fixture does not contain: " << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

// Parses and validates like load_world_file does, from text.
WorldSpec load_text(const std::string& text) {
  WorldSpec w = parse_world_yaml(text, "bad.yaml");
  validate_world(w);
  return w;
}

// The error must name the file, the field and (when given) the offending value.
void expect_error(const std::string& text, const std::string& field, const std::string& value) {
  try {
    load_text(text);
    FAIL() << "accepted a bad world; expected an error on " << field;
  } catch (const WorldError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("bad.yaml", 0), 0u) << msg;
    EXPECT_NE(msg.find(field), std::string::npos) << "field '" << field << "' not in: " << msg;
    EXPECT_NE(msg.find(value), std::string::npos) << "value '" << value << "' not in: " << msg;
  }
}

TEST(WorldFile, TheIssueExampleParsesWithEveryField) {
  const WorldSpec w = load_text(kGood);
  EXPECT_EQ(w.name, "t");
  EXPECT_DOUBLE_EQ(w.room.width_m, 6.0);
  ASSERT_EQ(w.walls.size(), 1u);
  EXPECT_DOUBLE_EQ(w.walls[0].to.y, 2.0);
  EXPECT_DOUBLE_EQ(w.robot.start.yaw, 0.785);
  EXPECT_DOUBLE_EQ(w.goal.tolerance_m, 0.3);
  EXPECT_EQ(w.lidar.beams, 360);
  EXPECT_DOUBLE_EQ(w.odometry.alpha[2], 0.05);
  ASSERT_EQ(w.obstacles.size(), 4u);
  EXPECT_EQ(w.obstacles[2].type, ObstacleType::kPolygon);
  EXPECT_EQ(w.obstacles[3].type, ObstacleType::kPerson);
  EXPECT_EQ(w.obstacles[3].mode, PathMode::kPingPong);
  EXPECT_DOUBLE_EQ(w.obstacles[3].speed_mps, 0.8);
}

TEST(WorldFile, MalformedYamlNamesTheLine) {
  try {
    load_text("name: t\nroom: {width_m: 6.0, height_m: [\n");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_TRUE(std::regex_search(std::string(e.what()), std::regex("^bad\\.yaml:[0-9]+:[0-9]+: malformed YAML")))
        << e.what();
  }
  EXPECT_THROW(load_text(""), WorldError);
  EXPECT_THROW(load_text("- just\n- a list\n"), WorldError);
}

TEST(WorldFile, UnknownKeysAreRejectedByName) {
  expect_error(replace(kGood, "dt_s: 0.2", "dt_s: 0.2\nspeed_of_light: 3"), "speed_of_light",
               "unknown key");
  expect_error(replace(kGood, "radius_m: 0.25}", "radius: 0.25}"), "obstacles[0].radius",
               "unknown key 'radius' - did you mean 'radius_m'?");
  expect_error(replace(kGood, "noise_std_m: 0.01}", "noise_std_m: 0.01, nois: 1}"), "lidar.nois",
               "nois");
}

// The goal is optional in the file: explore mode needs none, and activeslam_run refuses the
// goal modes on such a world (cli.reject.bad_missing_goal, cli.explore.goal_modes_refuse).
TEST(WorldFile, AWorldWithoutAGoalLoadsAndWritesWithoutOne) {
  const auto w = load_text(replace(kGood, "goal: {position: [5.2, 5.2], tolerance_m: 0.3}\n", ""));
  EXPECT_FALSE(w.has_goal);
  EXPECT_EQ(world_to_yaml(w).find("goal"), std::string::npos);
  EXPECT_TRUE(load_text(kGood).has_goal);
}

TEST(WorldFile, MissingRequiredKeys) {
  expect_error(replace(kGood, "name: t\n", ""), "name", "missing required key 'name'");
  expect_error(replace(kGood, "center: [2.0, 2.5], ", ""), "obstacles[0].center", "missing");
  expect_error(replace(kGood, "width_m: 6.0, ", ""), "room.width_m", "missing");
}

TEST(WorldFile, WrongTypes) {
  expect_error(replace(kGood, "dt_s: 0.2", "dt_s: fast"), "dt_s", "'fast'");
  expect_error(replace(kGood, "beams: 360", "beams: 36.5"), "lidar.beams", "36.5");
  expect_error(replace(kGood, "start: [0.8, 0.8, 0.785]", "start: [0.8, 0.8]"), "robot.start",
               "[0.8, 0.8]");
  expect_error(replace(kGood, "room: {width_m: 6.0, height_m: 6.0, wall_thickness_m: 0.1}", "room: 6"),
               "room",
               "expected a map");
  expect_error(replace(kGood, "type: box", "type: pyramid"), "obstacles[1].type", "pyramid");
  expect_error(replace(kGood, "mode: pingpong", "mode: sometimes"), "obstacles[3].mode",
               "sometimes");
  expect_error(replace(kGood, "model: turtlebot2", "model: roomba"), "robot.model", "roomba");
}

TEST(WorldFile, NanAndInfAreRejected) {
  expect_error(replace(kGood, "radius_m: 0.25}", "radius_m: .nan}"), "obstacles[0].radius_m",
               "nan");
  expect_error(replace(kGood, "range_max_m: 12.0", "range_max_m: .inf"), "lidar.range_max_m",
               "inf");
  expect_error(replace(kGood, "start: [0.8, 0.8, 0.785]", "start: [0.8, -.inf, 0.785]"),
               "robot.start[1]", "inf");
}

TEST(WorldFile, NegativeOrZeroSizes) {
  expect_error(replace(kGood, "width_m: 6.0", "width_m: -6.0"), "room.width_m", "-6");
  expect_error(replace(kGood, "radius_m: 0.25}", "radius_m: 0}"), "obstacles[0].radius_m", "0");
  expect_error(replace(kGood, "size_m: [0.5, 0.5]", "size_m: [0.5, -0.1]"), "obstacles[1].size_m",
               "-0.1");
  expect_error(replace(kGood, "dt_s: 0.2", "dt_s: 0"), "dt_s", "0");
  expect_error(replace(kGood, "tolerance_m: 0.3", "tolerance_m: -1"), "goal.tolerance_m", "-1");
  expect_error(replace(kGood, "2.0], thickness_m: 0.1}", "2.0], thickness_m: 0.0}"),
               "walls[0].thickness_m",
               "0.0");
  expect_error(replace(kGood, "alpha: [0.05, 0.01, 0.05, 0.01]", "alpha: [0.05, -0.01, 0.05, 0.01]"),
               "odometry.alpha[1]", "-0.01");
  expect_error(replace(kGood, "max_steps: 500", "max_steps: 0"), "max_steps", "0");
  // Larger than any planner takes: refused here, naming the file, not when the planner starts.
  expect_error(replace(kGood, "start: [0.8, 0.8, 0.785]}", "start: [0.8, 0.8, 0.785], radius_m: 2.5}"),
               "robot.radius_m", "2.5");
}

TEST(WorldFile, StartOrGoalInsideAnObstacleOrOutsideTheRoom) {
  expect_error(replace(kGood, "start: [0.8, 0.8, 0.785]", "start: [2.0, 2.4, 0.0]"), "robot.start",
               "obstacles[0] (cylinder)");
  expect_error(replace(kGood, "start: [0.8, 0.8, 0.785]", "start: [7.0, 0.8, 0.0]"), "robot.start",
               "[7, 0.8, 0]");
  expect_error(replace(kGood, "position: [5.2, 5.2]", "position: [4.0, 3.1]"), "goal.position",
               "obstacles[1] (box)");
  expect_error(replace(kGood, "position: [5.2, 5.2]", "position: [5.2, -1.0]"), "goal.position",
               "[5.2, -1]");
  // Touching a wall counts: the robot's disc would overlap it.
  expect_error(replace(kGood, "start: [0.8, 0.8, 0.785]", "start: [0.1, 0.8, 0.0]"), "robot.start",
               "[0.1, 0.8, 0]");
  expect_error(replace(kGood, "start: [0.8, 0.8, 0.785]", "start: [3.1, 1.0, 0.0]"), "robot.start",
               "walls[0]");
}

TEST(WorldFile, LidarNeedsABeamAndRangeMinBelowRangeMax) {
  expect_error(replace(kGood, "beams: 360", "beams: 0"), "lidar.beams", "0");
  expect_error(replace(kGood, "range_min_m: 0.15", "range_min_m: 12.0"), "lidar.range_min_m",
               "12");
  expect_error(replace(kGood, "range_min_m: 0.15", "range_min_m: 13"), "lidar.range_min_m", "13");
}

TEST(WorldFile, AbsurdSizesAreRejectedBeforeTheyCostMemoryOrTime) {
  expect_error(replace(kGood, "beams: 360", "beams: 100000000"), "lidar.beams", "100000000");
  expect_error(replace(kGood, "dt_s: 0.2", "dt_s: 0.2\nsubsteps: 5000000"), "substeps", "5000000");
  expect_error(replace(kGood, "width_m: 6.0", "width_m: 1e7"), "room.width_m", "1e7");
}

TEST(WorldFile, BadPolygonsAndPeople) {
  expect_error(replace(kGood, "[[1.0, 4.0], [1.5, 4.0], [1.2, 4.6]]",
                       "[[1.0, 4.0], [1.5, 4.0], [1.2, 4.1], [1.5, 4.6], [1.0, 4.6]]"),
               "obstacles[2].points", "not convex");
  expect_error(replace(kGood, "[[1.0, 4.0], [1.5, 4.0], [1.2, 4.6]]", "[[1.0, 4.0], [1.5, 4.0]]"),
               "obstacles[2].points", "at least 3");
  expect_error(replace(kGood, "[[1.0, 4.0], [1.5, 4.0], [1.2, 4.6]]",
                       "[[1.0, 4.0], [1.5, 4.0], [2.0, 4.0]]"),
               "obstacles[2].points", "collinear");
  expect_error(replace(kGood, "path: [[1.0, 3.0], [5.0, 3.0]]", "path: [[1.0, 3.0], [9.0, 3.0]]"),
               "obstacles[3].path[1]", "[9, 3]");
  expect_error(replace(kGood, "path: [[1.0, 3.0], [5.0, 3.0]]", "path: [[0.9, 0.9], [5.0, 3.0]]"),
               "obstacles[3].path", "starts on the robot");
  expect_error(replace(kGood, "center: [4.0, 3.0]", "center: [14.0, 3.0]"), "obstacles[1].center",
               "[14, 3]");
}

TEST(WorldFile, MissingFileIsAClearError) {
  try {
    load_world_file("/nonexistent/world.yaml");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/world.yaml"), std::string::npos);
  }
  EXPECT_THROW(resolve_world_path("no_such_world"), WorldError);
  EXPECT_THROW(load_world_file(ACTIVESLAM_WORLDS_DIR), WorldError);  // a directory
}

TEST(WorldFile, ErrorsNameTheLine) {
  try {
    load_text(replace(kGood, "size_m: [0.5, 0.5]", "size_m: [0.5, -0.1]"));
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:14:"), std::string::npos) << e.what();
  }
}

TEST(WorldFile, ShippedPaperWorldsLoadAndRun) {
  for (const char* name : {"two_static", "four_static", "dynamic"}) {
    const std::string path = resolve_world_path(name);
    EXPECT_NE(path.find("worlds/"), std::string::npos);
    const WorldSpec w = load_world_file(path);
    EXPECT_EQ(w.name, name);
    Simulator sim(w, 1);
    EXPECT_EQ(sim.scan().ranges_m.size(), static_cast<size_t>(w.lidar.beams));
  }
  EXPECT_EQ(resolve_world_path("four_static.yaml"), resolve_world_path("four_static"));
}

TEST(WorldFile, PaperWorldsBlockTheStraightLineToTheGoal) {
  for (const char* name : {"two_static", "four_static", "dynamic"}) {
    const WorldSpec w = load_world_file(resolve_world_path(name));
    // Drive straight at the goal: an obstacle must be in the way.
    WorldSpec straight = w;
    Simulator sim(straight, 1);
    const Pose2 s = w.robot.start;
    const double bearing = std::atan2(w.goal.position.y - s.y, w.goal.position.x - s.x);
    // Turn to face the goal, then go.
    while (std::fabs(wrap_angle(bearing - sim.ground_truth().X_WR.yaw)) > 0.02 &&
           !sim.last_result().done())
      sim.step({0.0, std::clamp(5.0 * wrap_angle(bearing - sim.ground_truth().X_WR.yaw), -1.0, 1.0)});
    while (!sim.last_result().done()) sim.step({0.4, 0.0});
    EXPECT_EQ(sim.last_result().outcome, Outcome::kCollision) << name;
    EXPECT_NE(sim.last_result().collided_with.find("obstacles"), std::string::npos) << name;
  }
}

TEST(WorldFile, LidarAngleNoiseIsReadAndCheckedAndZeroWithoutIt) {
  EXPECT_EQ(load_text(kGood).lidar.angle_noise_std_rad, 0.0);
  const std::string noisy =
      replace(kGood, "noise_std_m: 0.01}", "noise_std_m: 0.01, angle_noise_std_rad: 0.002}");
  EXPECT_DOUBLE_EQ(load_text(noisy).lidar.angle_noise_std_rad, 0.002);
  const WorldSpec b = parse_world_yaml(world_to_yaml(load_text(noisy)), "round_trip.yaml");
  EXPECT_DOUBLE_EQ(b.lidar.angle_noise_std_rad, 0.002);
  EXPECT_EQ(world_to_yaml(load_text(kGood)).find("angle_noise"), std::string::npos);
  expect_error(replace(kGood, "noise_std_m: 0.01}", "noise_std_m: 0.01, angle_noise_std_rad: -0.1}"),
               "lidar.angle_noise_std_rad", "-0.1");
}

TEST(WorldFile, WriteThenReadGivesTheSameWorld) {
  const WorldSpec a = load_text(kGood);
  const std::string yaml = world_to_yaml(a);
  const WorldSpec b = parse_world_yaml(yaml, "round_trip.yaml");
  validate_world(b);
  EXPECT_EQ(yaml, world_to_yaml(b));
  EXPECT_EQ(b.obstacles.size(), a.obstacles.size());
  EXPECT_DOUBLE_EQ(b.obstacles[3].path[1].x, 5.0);
}

}  // namespace
}  // namespace activeslam::sim
