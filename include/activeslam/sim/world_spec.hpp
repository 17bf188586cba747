#pragma once
// The description of a world as read from a world file (docs/worlds.md documents every key).
// Plain data: no physics-engine types, so loaders, generators and planners can share it.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "activeslam/common/config_error.hpp"
#include "activeslam/common/enum_names.hpp"
#include "activeslam/common/pose2.hpp"
#include "activeslam/sensors/lidar.hpp"
#include "activeslam/sensors/odometry.hpp"

namespace activeslam::sim {

/// Sanity bounds on world-file values (a typo must not make a run hang or exhaust memory).
constexpr int kMaxBeams = 65536;
constexpr int kMaxSubsteps = 1000;
constexpr double kMaxRoomSide_m = 1000.0;

/// Axis-aligned room with its interior spanning [0, width] x [0, height]; the walls stand
/// outside the interior.
struct RoomSpec {
  double width_m = 6.0;
  double height_m = 6.0;
  double wall_thickness_m = 0.1;
};

/// A straight wall: a rectangle of the given thickness centred on the segment from-to.
struct WallSpec {
  Vec2 from;
  Vec2 to;
  double thickness_m = 0.1;
};

enum class ObstacleType { kCylinder, kBox, kPolygon, kPerson };
enum class PathMode { kPingPong, kLoop };

const char* to_string(ObstacleType t);
const char* to_string(PathMode m);

/// How a person moves: kBlind walks its path at constant speed whatever is around it;
/// kSocial follows its waypoints under the social-force model (sim/social_force.hpp).
enum class PersonBehavior { kBlind, kSocial };
inline constexpr common::EnumNames<PersonBehavior, 2> kPersonBehaviorNames{
    {{PersonBehavior::kBlind, "blind"}, {PersonBehavior::kSocial, "social"}}};
inline const char* to_string(PersonBehavior b) { return common::enum_name(kPersonBehaviorNames, b); }
/// Throws std::invalid_argument for an unknown name.
inline PersonBehavior parse_person_behavior(const std::string& s) {
  return common::parse_enum(kPersonBehaviorNames, s, "person behavior");
}

struct ObstacleSpec {
  ObstacleType type = ObstacleType::kCylinder;
  Vec2 center;                 ///< cylinder, box
  double radius_m = 0.25;      ///< cylinder, person
  Vec2 size_m{0.5, 0.5};       ///< box: full extent along its own x and y
  double yaw_rad = 0.0;        ///< box
  std::vector<Vec2> points;    ///< polygon: convex, 3-8 vertices, world frame
  // Person: walks `path` at speed_mps, back and forth (ping-pong) or round (loop),
  // starting start_offset_m along the path.
  double speed_mps = 0.8;
  std::vector<Vec2> path;
  PathMode mode = PathMode::kPingPong;
  double start_offset_m = 0.0;
  PersonBehavior behavior = PersonBehavior::kBlind;
};

/// The social-force model of walking people (Helbing & Molnar 1995) with the exponential
/// repulsion between surfaces of Helbing, Farkas & Vicsek 2000, one set for every social
/// person of a world. Accelerations are per unit mass; docs/worlds.md gives each default's
/// source.
struct SocialForceParams {
  double tau_s = 0.5;                 ///< relaxation time toward the desired velocity
  double person_a_mps2 = 25.0;        ///< repulsion from another person at contact
  double person_b_m = 0.08;           ///< its decay length
  double robot_a_mps2 = 25.0;         ///< repulsion from the robot at contact
  double robot_b_m = 0.08;            ///< its decay length
  double wall_a_mps2 = 25.0;          ///< repulsion from a wall or static obstacle at contact
  double wall_b_m = 0.08;             ///< its decay length
  double fov_lambda = 0.1;            ///< weight of what is straight behind (1: isotropic)
  double side_bias = 0.2;             ///< rightward push per unit of repulsion from ahead
  double max_speed_factor = 1.3;      ///< speed cap as a multiple of the person's speed_mps
  double waypoint_tolerance_m = 0.3;  ///< a waypoint counts as reached this close
};
bool operator==(const SocialForceParams& a, const SocialForceParams& b);
inline bool operator!=(const SocialForceParams& a, const SocialForceParams& b) { return !(a == b); }

/// Turtlebot2 (Kobuki base) differential drive.
struct RobotSpec {
  std::string model = "turtlebot2";
  Pose2 start{0.8, 0.8, 0.0};          ///< X_WR at step 0
  double radius_m = 0.177;
  double mass_kg = 6.3;                ///< Kobuki base with the Turtlebot2 payload
  double max_speed_mps = 0.7;
  double max_yaw_rate_radps = 3.14;
  double max_accel_mps2 = 0.0;         ///< 0: no limit
  double max_yaw_accel_radps2 = 0.0;   ///< 0: no limit
};

struct GoalSpec {
  Vec2 position{5.2, 5.2};
  double tolerance_m = 0.3;            ///< reached when the robot centre is this close
};

struct WorldSpec {
  std::string name;
  std::string description;
  std::string source;                  ///< file it was read from, for messages
  double dt_s = 0.2;                   ///< control period
  int substeps = 4;                    ///< physics steps per control period
  int max_steps = 500;
  RoomSpec room;
  std::vector<WallSpec> walls;
  RobotSpec robot;
  GoalSpec goal;
  /// false: the world file names no goal (explore mode maps it; the goal modes refuse it).
  bool has_goal = true;
  sensors::LidarParams lidar;
  sensors::OdometryParams odometry;
  std::vector<ObstacleSpec> obstacles;
  SocialForceParams social;            ///< for the people whose behavior is kSocial
};

/// A world that cannot be used. what() reads "<file>: <field>: <problem>, got <value>".
class WorldError : public ConfigError {
 public:
  WorldError(const std::string& file, const std::string& field, const std::string& problem);
  WorldError(const ConfigError& e) : ConfigError(e) {}
};

}  // namespace activeslam::sim
