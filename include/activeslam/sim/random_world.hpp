#pragma once
// Seeded random worlds for training and evaluation: a room with static cylinders, boxes
// and convex polygons, walking people, and a start and goal that are clear of them.

#include <cstdint>

#include "activeslam/sim/world_spec.hpp"

namespace activeslam::sim {

struct RandomWorldParams {
  double room_min_m = 5.0;            ///< room sides are drawn in [room_min_m, room_max_m]
  double room_max_m = 9.0;
  int static_min = 2;                 ///< static obstacles, inclusive range
  int static_max = 7;
  int people_min = 0;                 ///< walking people, inclusive range
  int people_max = 1;
  double obstacle_min_m = 0.15;       ///< cylinder radius / half box side / polygon radius
  double obstacle_max_m = 0.45;
  double person_radius_m = 0.25;
  double person_speed_min_mps = 0.3;  ///< the paper's dynamic world: 0.6
  double person_speed_max_mps = 0.6;  ///< faster than 1.5x the robot's 0.4 m/s is not avoidable
  /// Half the length of a person's back-and-forth route, drawn in [min, max]. Shorter routes
  /// turn people round more often (a training knob: the test worlds keep the defaults).
  double person_route_half_min_m = 1.0;
  double person_route_half_max_m = 2.5;
  double gap_m = 0.6;                 ///< free space kept between static obstacles
  double start_goal_clearance_m = 0.5;   ///< beyond the robot's radius: room to turn at 0.2 m/s
  double min_start_goal_distance_m = 3.0;
};

/// The same (params, seed) always gives the same world; every result passes validate_world.
/// Throws std::runtime_error if no valid world is found in a bounded number of tries
/// (only with params that leave no room).
WorldSpec generate_random_world(const RandomWorldParams& params, std::uint64_t seed);

/// Seeded jitter of a given world, for evaluation over many episodes of one scenario: start
/// and goal positions, the start heading, static obstacles and people's routes each moved by
/// a uniform offset. Every result passes validate_world (draws that do not are redrawn).
struct JitterParams {
  double start_goal_m = 0.2;   ///< start and goal: uniform in [-this, this] per axis
  double start_yaw_rad = 0.3;
  double obstacle_m = 0.2;     ///< static obstacles and people's routes, per axis
};
/// Throws std::runtime_error if no valid jittered world is found in a bounded number of draws.
WorldSpec jitter_world(const WorldSpec& base, const JitterParams& params, std::uint64_t seed);

}  // namespace activeslam::sim
