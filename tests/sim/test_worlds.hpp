#pragma once
// Worlds built in code for the tests: a 20 x 20 m room with the robot in the middle, so
// that with range_max_m below 10 m every beam that misses the test's shapes is a miss.

#include "activeslam/sim/world_spec.hpp"

namespace activeslam::sim::testing {

inline WorldSpec open_room(double range_max_m = 8.0) {
  WorldSpec w;
  w.name = "test_open_room";
  w.source = "<test>";
  w.room = {20.0, 20.0, 0.1};
  w.robot.start = {10.0, 10.0, 0.0};
  w.goal.position = {18.0, 18.0};
  w.lidar.range_max_m = range_max_m;
  w.lidar.noise_std_m = 0.0;
  w.odometry.alpha = {0, 0, 0, 0};
  return w;
}

inline ObstacleSpec cylinder(double x, double y, double r) {
  ObstacleSpec o;
  o.type = ObstacleType::kCylinder;
  o.center = {x, y};
  o.radius_m = r;
  return o;
}

inline ObstacleSpec box(double x, double y, double sx, double sy, double yaw) {
  ObstacleSpec o;
  o.type = ObstacleType::kBox;
  o.center = {x, y};
  o.size_m = {sx, sy};
  o.yaw_rad = yaw;
  return o;
}

inline ObstacleSpec person(std::vector<Vec2> path, double speed, PathMode mode,
                           double offset = 0.0, double r = 0.25) {
  ObstacleSpec o;
  o.type = ObstacleType::kPerson;
  o.path = std::move(path);
  o.center = o.path.front();
  o.speed_mps = speed;
  o.mode = mode;
  o.start_offset_m = offset;
  o.radius_m = r;
  return o;
}

}  // namespace activeslam::sim::testing
