#pragma once
// activeslam_robot's settings (robot.yaml): where the drivers are, how the lidar sits on the
// base, how fast the robot may go and how close it may get, which planner and model, and
// where the map goes. Every key is documented in the example robot.yaml; unknown keys are
// errors naming file, line and key.

#include <cstdint>
#include <string>

#include "activeslam/bus/channels.hpp"
#include "activeslam/common/pose2.hpp"
#include "activeslam/nav/planner.hpp"
#include "activeslam/nav/safety.hpp"

namespace activeslam::node {

struct RobotConfig {
  std::string source;                                   ///< the file it was read from
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  double control_rate_hz = 5.0;      ///< CMD_VEL on wall-clock time (the policy's 0.2 s period)
  double stale_timeout_s = 0.4;      ///< SCAN or ODOM older than this: zero velocity, at once
  double plan_timeout_s = 1.0;       ///< the planner's last decision older than this: zero velocity
  Pose2 X_RL;                        ///< lidar mount in base_link: [x_m, y_m, yaw_rad]
  Pose2 X_MR_start;                  ///< the robot's pose at start, defining the map frame
  nav::SafetyParams safety;          ///< limits and stop distance
  nav::PlannerMode mode = nav::kDefaultPlannerMode;
  std::string model;                 ///< network (default d3qn_goal / d3qn_avoid)
  /// Explore mode: the viewpoint strategy, the drive that reaches each viewpoint, and
  /// whether to return to the start when done (planner.explore).
  nav::ExploreParams explore;
  std::string slam_config;           ///< FastSLAM settings file (docs/slam.yaml), or defaults
  std::uint64_t seed = 1;            ///< the particle filter's
  int particles = 0;                 ///< over slam_config's (0: the file's, or 30)
  double map_rate_hz = 1.0;          ///< MAP publishing rate
  std::string map_dir = "robot_map"; ///< map.pgm/.yaml/.png and trajectory.tum go here
  double map_save_period_s = 10.0;   ///< saved this often, and on exit
  double goal_tolerance_m = 0.3;     ///< within this of the goal: arrived, stop
  bus::channel::Names channels;      ///< SCAN, ODOM, CMD_VEL, ... unless renamed
};

/// Reads robot.yaml; relative paths in it (slam_config, map_dir) are taken from its folder.
/// Throws ConfigError naming the file, line, field and value.
RobotConfig load_robot_config(const std::string& path);
RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& source,
                               const std::string& base_dir = ".");

}  // namespace activeslam::node
