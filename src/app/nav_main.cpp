// activeslam_nav: pose estimation and planning over LCM, against activeslam_sim or a robot.
// Reads SCAN, ODOM, GOAL, INITIAL_POSE and EVENT; publishes POSE, POLICY and CMD_VEL.

#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>

#include "activeslam/app/cli.hpp"
#include "activeslam/node/nav_node.hpp"
#include "activeslam/bus/channels.hpp"
#include "activeslam/bus/log.hpp"

using namespace activeslam;

using app::wall_utime;

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_nav: pose estimate and goal seeking over LCM"};
  std::string url = bus::default_lcm_url(), log_path;
  node::NavParams params;
  bool exit_at_end = false;
  double max_s = 0.0;
  cli.add_option("--lcm-url", url, "LCM URL")->capture_default_str();
  cli.add_option("--log", log_path, "record all traffic to this LCM log");
  cli.add_option("--stale-timeout-s", params.stale_timeout_s,
                 "stop the robot when SCAN or ODOM are older than this")
      ->capture_default_str();
  app::NavOptions nav_options;
  nav_options.add_to(cli, params);
  cli.add_option("--map-rate-hz", params.map_rate_hz, "MAP publishing rate (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cli.add_flag("--exit-at-episode-end", exit_at_end, "exit when an EVENT ends the episode");
  cli.add_option("--max-s", max_s, "exit after this many seconds (0: never)");
  CLI11_PARSE(cli, argc, argv);

  if (!nav_options.apply(params, "activeslam_nav")) return 2;
  app::install_stop_handlers();
  try {
    bus::Bus bus(url);
    std::unique_ptr<bus::LogWriter> log;
    if (!log_path.empty()) log = std::make_unique<bus::LogWriter>(bus, log_path, wall_utime);
    node::NavNode node(bus, params, wall_utime);
    const auto t0 = std::chrono::steady_clock::now();
    while (!app::g_stop_requested) {
      bus.handle(20);
      node.check_inputs();
      if (exit_at_end && node.episode_over()) break;
      if (max_s > 0 && std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(max_s))
        break;
    }
    // Leave the robot standing.
    activeslam::velocity_command_t stop;
    stop.utime = node.planner().last_pose() ? node.planner().last_pose()->utime : 0;
    stop.v_mps = stop.omega_radps = 0.0;
    bus.publish(bus::channel::kCmdVel, stop);
    std::cout << "activeslam_nav: " << node.ticks() << " control steps, " << bus.total_dropped()
              << " bad messages dropped\n";
  } catch (const std::exception& e) {
    std::cerr << "activeslam_nav: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
