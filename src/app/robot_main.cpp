// activeslam_robot: FastSLAM and the planner against a real robot's drivers over LCM.
// Subscribes to SCAN and ODOM (and GOAL, INITIAL_POSE); publishes CMD_VEL at the control
// rate on wall-clock time through the safety filter, and POSE, MAP, POLICY and EVENT for
// monitoring (node::RobotController). The contract a driver must keep is in README.md,
// "On a robot".

#include <CLI/CLI.hpp>

#include <optional>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <thread>

#include "activeslam/app/cli.hpp"
#include "activeslam/common/config_error.hpp"
#include "activeslam/node/robot_controller.hpp"

using namespace activeslam;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_robot: SLAM and the planner against a robot's drivers over LCM"};
  std::string config_path, map_out;
  std::vector<double> goal_xy;
  double max_s = 0.0;
  bool quiet = false;
  int slam_delay_ms = 0;
  cli.add_option("--config", config_path, "robot settings (robot.yaml documents every key)")
      ->required();
  cli.add_option("--goal", goal_xy, "goal X Y in the map frame, m (or send GOAL)")->expected(2);
  std::optional<nav::PlannerMode> mode;
  nav::ExploreStrategy strategy = nav::ExploreParams{}.explorer.strategy;
  nav::PlannerMode drive = nav::ExploreParams{}.drive;
  bool return_home = false;
  std::vector<std::string> mode_names;
  for (const auto& [v, n] : nav::kPlannerModeNames) mode_names.emplace_back(n);
  cli.add_option_function<std::string>(
         "--mode", [&mode](const std::string& s) { mode = nav::parse_planner_mode(s); },
         "planner, overriding the configuration's planner.mode; explore maps without a goal")
      ->check(CLI::IsMember(mode_names));
  auto* strategy_opt = app::add_enum_option(cli, "--explore-strategy", strategy, nav::kExploreStrategyNames,
                                            "explore: information or nearest, overriding planner.explore.strategy "
                                            "(docs/exploration.md)");
  auto* drive_opt = cli.add_option_function<std::string>(
                           "--explore-drive", [&drive](const std::string& s) { drive = nav::parse_planner_mode(s); },
                           "explore: classical or hybrid, overriding planner.explore.drive")
                        ->check(CLI::IsMember({"classical", "hybrid"}));
  cli.add_flag("--return-home", return_home,
               "explore: drive back to the start once nothing is left to explore (or planner.explore.return_home)");
  cli.add_option("--map-out", map_out, "map and trajectory folder (overrides map.dir)");
  cli.add_option("--max-s", max_s, "exit after this many seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--quiet", quiet, "no progress lines");
  cli.add_option("--test-slam-delay-ms", slam_delay_ms,
                 "test hook: sleep this long after every SLAM update (the control loop must not wait)")
      ->check(CLI::Range(0, 60000));
  CLI11_PARSE(cli, argc, argv);

  for (double g : goal_xy)
    if (!std::isfinite(g)) {
      std::cerr << "activeslam_robot: --goal: expected two finite numbers (X Y, m), got " << g << '\n';
      return 2;
    }
  node::RobotConfig cfg;
  try {
    cfg = node::load_robot_config(config_path);
  } catch (const ConfigError& e) {
    std::cerr << "activeslam_robot: invalid configuration: " << e.what() << '\n';
    return 2;
  }
  if (!map_out.empty()) cfg.map_dir = map_out;
  if (mode) cfg.mode = *mode;
  if (strategy_opt->count() > 0) cfg.explore.explorer.strategy = strategy;
  if (drive_opt->count() > 0) cfg.explore.drive = drive;
  if (return_home) cfg.explore.return_home = true;
  node::NavParams params;
  try {
    params = node::robot_nav_params(cfg);
  } catch (const std::exception& e) {
    std::cerr << "activeslam_robot: " << cfg.source << ": " << e.what() << '\n';
    return 2;
  }
  if (slam_delay_ms > 0)
    params.after_slam_update = [slam_delay_ms] { std::this_thread::sleep_for(std::chrono::milliseconds(slam_delay_ms)); };
  try {
    fs::create_directories(cfg.map_dir);
  } catch (const std::exception& e) {
    std::cerr << "activeslam_robot: cannot create the map folder '" << cfg.map_dir << "': " << e.what() << '\n';
    return 2;
  }

  app::install_stop_handlers();
  try {
    bus::Bus bus(cfg.lcm_url);
    const auto steady_us = [] {
      return std::chrono::duration_cast<std::chrono::microseconds>(
                 std::chrono::steady_clock::now().time_since_epoch())
          .count();
    };
    node::RobotController controller(bus, cfg, params, app::wall_utime, steady_us, quiet);
    if (goal_xy.size() == 2) controller.send_goal(goal_xy[0], goal_xy[1]);
    const std::int64_t t0 = steady_us();
    while (!app::g_stop_requested) {
      const std::int64_t wait_us = controller.until_next_cycle_us();
      if (wait_us > 0) {
        // Short waits: the cycle is due on time, a stale-input stop and what the planning
        // thread published go out within ~5 ms.
        bus.handle(static_cast<int>(std::clamp<std::int64_t>(wait_us / 1000, 1, 5)));
        controller.poll();
        continue;
      }
      controller.cycle();
      if (max_s > 0 && (steady_us() - t0) * 1e-6 > max_s) break;
    }
    controller.shutdown();
    std::cout << "activeslam_robot: " << controller.summary() << '\n';
  } catch (const std::exception& e) {
    std::cerr << "activeslam_robot: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
