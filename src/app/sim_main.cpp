// activeslam_sim: the simulator alone, over LCM - the stand-in for the robot drivers.
// Publishes SCAN, ODOM, GROUND_TRUTH, GOAL, INITIAL_POSE and EVENT; obeys CMD_VEL.
//   lock-step (default): each step waits for the CMD_VEL answering its scan, so the run goes
//     as fast as the planner keeps up and gives the same trajectory as activeslam_run;
//   --realtime: steps every dt_s of wall-clock time with the latest command, as a robot would.

#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include "activeslam/app/cli.hpp"
#include "activeslam/report/outputs.hpp"
#include "activeslam/node/sim_node.hpp"
#include "activeslam/bus/log.hpp"
#include "activeslam/sim/world_io.hpp"

using namespace activeslam;
using Clock = std::chrono::steady_clock;

using app::wall_utime;

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_sim: the simulated Turtlebot2 over LCM"};
  std::string world_arg, log_path, out_path, url = bus::default_lcm_url();
  std::uint64_t seed = 1;
  bool realtime = false, quiet = false;
  int max_steps = 0;
  double wait_s = 30.0, cmd_timeout_s = 0.5;
  cli.add_option("--world", world_arg, "world file or name in worlds/")->required();
  cli.add_option("--seed", seed, "seed of every random source")->capture_default_str();
  cli.add_flag("--realtime", realtime, "step at wall-clock pace with the latest command");
  cli.add_option("--lcm-url", url, "LCM URL")->capture_default_str();
  cli.add_option("--log", log_path, "record all traffic to this LCM log");
  cli.add_option("--wait-s", wait_s,
                 "lock-step: give up when no CMD_VEL answers a step for this long")
      ->capture_default_str();
  cli.add_option("--cmd-timeout-s", cmd_timeout_s,
                 "real time: a command older than this is replaced by zero velocity")
      ->capture_default_str();
  cli.add_option("--trajectory", out_path, "write the true trajectory here (TUM format)");
  cli.add_option("--max-steps", max_steps, "override the world's max_steps")
      ->check(CLI::PositiveNumber);
  cli.add_flag("--quiet", quiet, "no summary");
  CLI11_PARSE(cli, argc, argv);

  const auto loaded = app::load_world_or_report(world_arg, "activeslam_sim");
  if (!loaded) return 2;
  sim::WorldSpec world = *loaded;
  if (max_steps > 0) world.max_steps = max_steps;
  app::install_stop_handlers();

  try {
    bus::Bus bus(url);
    node::SimNode node(bus, world, seed, realtime ? std::function<std::int64_t()>(wall_utime) : nullptr);
    std::unique_ptr<bus::LogWriter> log;
    if (!log_path.empty()) log = std::make_unique<bus::LogWriter>(bus, log_path, wall_utime);
    const auto dt = std::chrono::microseconds(static_cast<std::int64_t>(world.dt_s * 1e6));
    const auto republish = std::chrono::milliseconds(200);
    auto next_tick = Clock::now() + dt;
    std::vector<std::int64_t> utimes{node.utime()};
    std::vector<Pose2> poses{node.simulator().ground_truth().X_WR};
    auto record = [&] {
      utimes.push_back(node.utime());
      poses.push_back(node.simulator().ground_truth().X_WR);
    };

    while (!node.simulator().last_result().done() && !app::g_stop_requested) {
      node.publish_observation();
      if (realtime) {
        while (Clock::now() < next_tick && !app::g_stop_requested) {
          const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next_tick - Clock::now());
          bus.handle(static_cast<int>(std::max<std::int64_t>(1, left.count())));
        }
        next_tick += dt;
        node.step(static_cast<std::int64_t>(cmd_timeout_s * 1e6));
        record();
        continue;
      }
      const auto start = Clock::now();
      auto last_publish = start;
      while (!node.has_answer() && !app::g_stop_requested) {
        bus.handle(20);
        if (Clock::now() - last_publish > republish) {  // a planner that started late
          node.publish_observation();
          last_publish = Clock::now();
        }
        if (wait_s > 0 && Clock::now() - start > std::chrono::duration<double>(wait_s)) {
          std::cerr << "activeslam_sim: no CMD_VEL answered step "
                    << node.simulator().last_result().step << " within " << wait_s
                    << " s; stopping\n";
          return 1;
        }
      }
      if (app::g_stop_requested) break;
      node.step();
      record();
    }
    if (!out_path.empty()) report::write_tum(out_path, utimes, poses);
    bus.handle(0);
    const auto& r = node.simulator().last_result();
    if (!quiet)
      std::cout << world.name << " seed " << seed << ": " << sim::to_string(r.outcome)
                << (r.collided_with.empty() ? "" : " with " + r.collided_with) << " after "
                << r.step << " steps (" << node.unanswered_steps() << " without an answer); "
                << bus.total_dropped() << " bad messages dropped\n";
  } catch (const std::exception& e) {
    std::cerr << "activeslam_sim: " << e.what() << '\n';
    return 1;
  }
  return app::g_stop_requested ? 130 : 0;
}
