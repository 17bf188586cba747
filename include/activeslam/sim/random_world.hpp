#pragma once
// Seeded random worlds for training and evaluation, in one of several layouts: a room with
// static cylinders, boxes and convex polygons; an office floor of rooms joined by doors; or a
// corridor network. People walk in them, and the start and goal are clear of everything.

#include <cstdint>
#include <string>

#include "activeslam/common/enum_names.hpp"
#include "activeslam/sim/world_spec.hpp"

namespace activeslam::sim {

enum class WorldLayout { kRoom, kOffice, kCorridors, kMix };
inline constexpr common::EnumNames<WorldLayout, 4> kWorldLayoutNames{{{WorldLayout::kRoom, "room"},
                                                                      {WorldLayout::kOffice, "office"},
                                                                      {WorldLayout::kCorridors, "corridors"},
                                                                      {WorldLayout::kMix, "mix"}}};
inline const char* to_string(WorldLayout l) { return common::enum_name(kWorldLayoutNames, l); }
/// Throws std::invalid_argument for a name not in kWorldLayoutNames.
inline WorldLayout parse_world_layout(const std::string& s) {
  return common::parse_enum(kWorldLayoutNames, s, "world layout");
}

struct RandomWorldParams {
  /// kMix draws room, office or corridors per seed. The room fields below apply to kRoom; the
  /// obstacle, person and start-goal fields to every layout.
  WorldLayout layout = WorldLayout::kRoom;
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

  // Office: a floor split into rooms by interior walls, one door in each.
  double office_width_min_m = 8.0;    ///< floor width drawn in [min, max]
  double office_width_max_m = 20.0;
  double office_height_min_m = 6.0;   ///< floor height drawn in [min, max]
  double office_height_max_m = 15.0;
  int office_rooms_min = 2;           ///< rooms, inclusive range (fewer when the floor is small)
  int office_rooms_max = 6;
  double office_room_min_m = 2.5;     ///< no room side is shorter
  double door_min_m = 0.8;            ///< clear door width drawn in [min, max]
  double door_max_m = 1.2;
  double interior_wall_m = 0.1;       ///< interior wall thickness
  int clutter_per_room_min = 0;       ///< static obstacles per room, inclusive range
  int clutter_per_room_max = 3;
  double door_keep_clear_m = 0.8;     ///< no clutter this close to a door's opening (its approach)

  // Corridors: a grid of 2-4 by 2-3 junctions joined by a random spanning tree of corridors
  // (its leaves are dead ends) plus extra links; the blocks between corridors are boxes.
  double corridor_min_m = 1.2;        ///< corridor width drawn in [min, max]
  double corridor_max_m = 3.0;
  double corridor_block_min_m = 1.5;  ///< width of a block between two corridors, [min, max]
  double corridor_block_max_m = 3.5;
  double corridor_loop_prob = 0.25;   ///< each link beyond the spanning tree is open with this
  /// Top speed of people walking the robot's way in office and corridors (they overtake the
  /// robot's 0.4 m/s cruise when faster).
  double person_overtake_speed_max_mps = 0.7;
  /// In office and corridors each person walks the social-force model (behavior: social)
  /// with this probability, else blind: training sees both people who give way and people
  /// who do not.
  double person_social_prob = 0.5;
};

/// The same (params, seed) always gives the same world; every result passes validate_world.
/// Office and corridor worlds also have a collision-free start-goal path for the robot's disc,
/// passages at least the robot's diameter + 0.2 m wide, and people's routes clear of walls
/// and obstacles.
/// Throws std::runtime_error if no valid world is found in a bounded number of tries
/// (only with params that leave no room).
WorldSpec generate_random_world(const RandomWorldParams& params, std::uint64_t seed);
/// The layout generate_random_world draws for this seed (params.layout itself unless kMix).
WorldLayout layout_of(const RandomWorldParams& params, std::uint64_t seed);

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
