// robot.yaml: the documented example is what the defaults are; bad settings are refused
// naming the file, line, field and value.
#include "activeslam/node/robot_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "activeslam/common/config_error.hpp"

namespace activeslam::node {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_robot_config(yaml, "robot.yaml", "/cfg");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotConfig, TheDocumentedExampleHoldsTheDefaults) {
  const RobotConfig c = load_robot_config(ACTIVESLAM_DOCS_DIR "/robot.yaml");
  const RobotConfig d;
  EXPECT_EQ(c.lcm_url, d.lcm_url);
  EXPECT_EQ(c.control_rate_hz, d.control_rate_hz);
  EXPECT_EQ(c.stale_timeout_s, d.stale_timeout_s);
  EXPECT_EQ(c.safety.max_v_mps, d.safety.max_v_mps);
  EXPECT_EQ(c.safety.max_omega_radps, d.safety.max_omega_radps);
  EXPECT_EQ(c.safety.max_accel_mps2, d.safety.max_accel_mps2);
  EXPECT_EQ(c.safety.max_alpha_radps2, d.safety.max_alpha_radps2);
  EXPECT_EQ(c.safety.robot_radius_m, d.safety.robot_radius_m);
  EXPECT_EQ(c.safety.stop_distance_m, d.safety.stop_distance_m);
  EXPECT_EQ(c.goal_tolerance_m, d.goal_tolerance_m);
  EXPECT_EQ(c.mode, d.mode);
  EXPECT_EQ(c.model, d.model);
  EXPECT_EQ(c.explore.explorer.strategy, d.explore.explorer.strategy);
  EXPECT_EQ(c.explore.drive, d.explore.drive);
  EXPECT_EQ(c.explore.return_home, d.explore.return_home);
  EXPECT_EQ(c.seed, d.seed);
  EXPECT_EQ(c.particles, 30);
  EXPECT_EQ(c.map_rate_hz, d.map_rate_hz);
  EXPECT_EQ(c.map_save_period_s, d.map_save_period_s);
  EXPECT_EQ(c.channels.scan, d.channels.scan);
  EXPECT_EQ(c.channels.odom, d.channels.odom);
  EXPECT_EQ(c.channels.cmd_vel, d.channels.cmd_vel);
  EXPECT_EQ(c.channels.initial_pose, d.channels.initial_pose);
  EXPECT_EQ(c.channels.goal, d.channels.goal);
  EXPECT_EQ(c.channels.pose, d.channels.pose);
  EXPECT_EQ(c.channels.map, d.channels.map);
  EXPECT_EQ(c.channels.policy, d.channels.policy);
  EXPECT_EQ(c.channels.event, d.channels.event);
  // A relative map folder is taken from the file's folder.
  EXPECT_EQ(c.map_dir, std::string(ACTIVESLAM_DOCS_DIR) + "/robot_map");
}

TEST(RobotConfig, ReadsEverySetting) {
  const RobotConfig c = parse_robot_config(R"(
lcm_url: "udpm://239.255.76.67:7667?ttl=0"
control_rate_hz: 10
stale_timeout_s: 0.3
lidar_mount: [0.05, 0.0, 3.14159]
start_pose: [1.0, 2.0, 0.5]
limits: {max_v_mps: 0.3, max_omega_radps: 0.8, max_accel_mps2: 0.5, max_alpha_radps2: 2.0}
safety: {robot_radius_m: 0.2, stop_distance_m: 0.1, goal_tolerance_m: 0.25}
planner: {mode: hybrid, model: nets/mine.onnx, explore: {strategy: nearest, drive: hybrid, return_home: true}}
slam: {config: slam.yaml, particles: 12, seed: 4, map_rate_hz: 0.5}
map: {dir: /data/maps, save_period_s: 5}
channels: {scan: ODOM, odom: WHEEL_ODOM, cmd_vel: KOBUKI_CMD}
)", "robot.yaml", "/cfg");
  EXPECT_EQ(c.control_rate_hz, 10);
  EXPECT_EQ(c.X_RL.x, 0.05);
  EXPECT_EQ(c.X_MR_start.yaw, 0.5);
  EXPECT_EQ(c.safety.max_accel_mps2, 0.5);
  EXPECT_EQ(c.safety.stop_distance_m, 0.1);
  EXPECT_EQ(c.mode, nav::PlannerMode::kHybrid);
  EXPECT_EQ(c.model, "/cfg/nets/mine.onnx");
  EXPECT_EQ(c.explore.explorer.strategy, nav::ExploreStrategy::kNearest);
  EXPECT_EQ(c.explore.drive, nav::PlannerMode::kHybrid);
  EXPECT_TRUE(c.explore.return_home);
  EXPECT_EQ(c.slam_config, "/cfg/slam.yaml");
  EXPECT_EQ(c.seed, 4u);
  EXPECT_EQ(c.particles, 12);
  EXPECT_EQ(c.map_dir, "/data/maps");
  EXPECT_EQ(c.map_save_period_s, 5);
  EXPECT_EQ(c.channels.scan, "ODOM");  // a name another channel had by default, now free
  EXPECT_EQ(c.channels.odom, "WHEEL_ODOM");
  EXPECT_EQ(c.channels.cmd_vel, "KOBUKI_CMD");
  EXPECT_EQ(c.channels.pose, "POSE");
}

TEST(RobotConfig, ReadsTheExplorerSettingsFileFromItsFolder) {
  const RobotConfig c = parse_robot_config("planner: {explore: {config: explore.yaml}}\n", "robot.yaml",
                                           ACTIVESLAM_DOCS_DIR);
  EXPECT_DOUBLE_EQ(c.explore.explorer.travel_weight_per_m, nav::ExplorerParams{}.travel_weight_per_m);
  const std::string e = error_of("planner: {explore: {config: explore.yaml}}\n");
  EXPECT_NE(e.find("/cfg/explore.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open the explorer settings file"), std::string::npos) << e;
}

TEST(RobotConfig, RefusesBadSettingsByName) {
  auto refused = [](const std::string& yaml, const std::string& must_say) {
    const std::string e = error_of(yaml);
    EXPECT_NE(e.find(must_say), std::string::npos) << "for\n" << yaml << "\ngot: " << e;
    EXPECT_NE(e.find("robot.yaml"), std::string::npos) << e;
  };
  refused("control_rate: 5\n", "unknown key 'control_rate'");
  refused("limits: {max_v: 0.3}\n", "limits.max_v");
  refused("limits: {max_v_mps: -0.3}\n", "limits.max_v_mps");
  refused("control_rate_hz: fast\n", "expected a number");
  refused("control_rate_hz: 1000\n", "must be <= 100");
  refused("lcm_url: tcp://robot\n", "tcp://robot");
  refused("lidar_mount: [0.1, 0.2]\n", "lidar_mount");
  refused("planner: {mode: teleop}\n", "teleop");
  refused("planner: {explore: {strategy: largest}}\n", "planner.explore.strategy");
  refused("planner: {explore: {drive: d3qn}}\n", "planner.explore.drive");
  refused("planner: {explore: {home: true}}\n", "unknown key 'home'");
  refused("planner: {explore: {return_home: maybe}}\n", "planner.explore.return_home");
  refused("safety: {stop_distance_m: .nan}\n", "safety.stop_distance_m");
  refused("safety: {robot_radius_m: 2.5}\n", "safety.robot_radius_m");
  refused("map: {save_period_s: 0}\n", "map.save_period_s");
  refused("channels: {scan: LIDAR, odom: LIDAR}\n", "is also the");
  refused("channels: {scan: \"\"}\n", "channels.scan");
  refused("channels: {laser: LIDAR}\n", "unknown key 'laser'");
  refused("slam: {particles: 0}\n", "slam.particles");
  refused("", "empty");
  refused("limits: [1, 2\n", "malformed YAML");
  EXPECT_THROW(load_robot_config("/nonexistent/robot.yaml"), ConfigError);
}

}  // namespace
}  // namespace activeslam::node
