// activeslam_robot: FastSLAM and the planner against a real robot's drivers over LCM.
// Subscribes to SCAN and ODOM (and GOAL, INITIAL_POSE); publishes CMD_VEL at the control
// rate on wall-clock time through the safety filter, and POSE, MAP, POLICY and EVENT for
// monitoring. The contract a driver must keep is in README.md, "On a robot".

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "activeslam/app/cli.hpp"
#include "activeslam/app/metrics.hpp"
#include "activeslam/app/nav_node.hpp"
#include "activeslam/app/outputs.hpp"
#include "activeslam/app/robot_config.hpp"
#include "activeslam/bus/channels.hpp"
#include "activeslam/bus/messages.hpp"
#include "activeslam/common/config_error.hpp"
#include "activeslam/nav/safety.hpp"

using namespace activeslam;
namespace ch = bus::channel;
namespace fs = std::filesystem;
using app::wall_utime;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The map and the SLAM trajectory, each file written beside and renamed into place, so that
// a kill while saving leaves the previous complete file.
void save_map(const app::NavNode& node, const std::string& dir) {
  const auto grid = node.estimator().map();
  const fs::path tmp = fs::path(dir) / ".saving";
  fs::create_directories(tmp);
  std::vector<std::string> names;
  if (grid) {
    app::write_map(tmp.string(), *grid);
    names = {"map.pgm", "map.png", "map.yaml"};  // the yaml last: it names the image
  }
  std::vector<std::int64_t> utime;
  std::vector<Pose2> poses;
  for (const auto& e : node.estimates()) {
    utime.push_back(e.utime);
    poses.push_back(e.X_MR);
  }
  app::write_tum((tmp / "trajectory.tum").string(), utime, poses);
  names.push_back("trajectory.tum");
  for (const auto& n : names) fs::rename(tmp / n, fs::path(dir) / n);
}

void publish_event(bus::Bus& bus, const std::string& channel, std::int8_t type, const std::string& detail, std::int32_t step) {
  activeslam::episode_event_t e;
  e.utime = wall_utime();
  e.step = step;
  e.type = type;
  e.seed = 0;
  e.world = "robot";
  e.detail = detail;
  bus.publish(channel, e);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_robot: SLAM and the planner against a robot's drivers over LCM"};
  std::string config_path, map_out;
  std::vector<double> goal_xy;
  double max_s = 0.0;
  bool quiet = false;
  cli.add_option("--config", config_path, "robot settings (robot.yaml documents every key)")
      ->required();
  cli.add_option("--goal", goal_xy, "goal X Y in the map frame, m (or send GOAL)")->expected(2);
  cli.add_option("--map-out", map_out, "map and trajectory folder (overrides map.dir)");
  cli.add_option("--max-s", max_s, "exit after this many seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--quiet", quiet, "no progress lines");
  CLI11_PARSE(cli, argc, argv);

  for (double g : goal_xy)
    if (!std::isfinite(g)) {
      std::cerr << "activeslam_robot: --goal: expected two finite numbers (X Y, m), got " << g << '\n';
      return 2;
    }
  app::RobotConfig cfg;
  try {
    cfg = app::load_robot_config(config_path);
  } catch (const ConfigError& e) {
    std::cerr << "activeslam_robot: invalid configuration: " << e.what() << '\n';
    return 2;
  }
  if (!map_out.empty()) cfg.map_dir = map_out;
  app::NavParams params;
  params.planner.mode = cfg.mode;
  params.planner.model = cfg.model;
  params.seed = cfg.seed;
  params.X_RL = cfg.X_RL;
  params.stale_timeout_s = cfg.stale_timeout_s;
  params.map_rate_hz = cfg.map_rate_hz;
  params.publish_cmd_vel = false;
  params.initial_pose_once = true;
  params.default_start = cfg.X_MR_start;  // unless a driver sends INITIAL_POSE first
  params.log_prefix = "activeslam_robot";
  params.accept_clock_restart = true;
  params.channels = cfg.channels;
  try {
    if (!cfg.slam_config.empty()) params.slam = slam::load_rbpf_params(cfg.slam_config, params.slam);
    if (cfg.particles > 0) params.slam.particles = cfg.particles;
    nav::make_planner(params.planner);  // a missing or mismatched model fails here, not later
  } catch (const std::exception& e) {
    std::cerr << "activeslam_robot: " << cfg.source << ": " << e.what() << '\n';
    return 2;
  }
  try {
    fs::create_directories(cfg.map_dir);
  } catch (const std::exception& e) {
    std::cerr << "activeslam_robot: cannot create the map folder '" << cfg.map_dir << "': " << e.what() << '\n';
    return 2;
  }

  app::install_stop_handlers();
  try {
    bus::Bus bus(cfg.lcm_url);
    // Scan arrival, seen before the SLAM and planner handlers run on it: the control
    // cycle's latency is from here to the planner's decision.
    std::optional<Clock::time_point> scan_arrived;
    bus.subscribe<activeslam::laser_scan_t>(cfg.channels.scan, [&](const activeslam::laser_scan_t&) {
      scan_arrived = Clock::now();
    });
    app::NavNode node(bus, params, wall_utime);
    nav::SafetyFilter safety(cfg.safety);
    const double period_s = 1.0 / cfg.control_rate_hz;

    std::optional<activeslam::velocity_command_t> wish;
    Clock::time_point wish_time;
    std::vector<double> latency_ms;
    std::uint64_t overruns = 0, late_wakeups = 0, cycles = 0, stops = 0;
    node.planner().on_command = [&](const activeslam::velocity_command_t& c, const nav::Decision&) {
      wish = c;
      wish_time = Clock::now();
      if (scan_arrived) {
        const double ms = std::chrono::duration<double, std::milli>(wish_time - *scan_arrived).count();
        latency_ms.push_back(ms);
        if (ms > period_s * 1e3) ++overruns;
        scan_arrived.reset();
      }
    };
    if (goal_xy.size() == 2) {
      activeslam::goal_t g;
      g.utime = wall_utime();
      g.x_m = goal_xy[0];
      g.y_m = goal_xy[1];
      g.tolerance_m = cfg.goal_tolerance_m;
      bus.publish(cfg.channels.goal, g);
    }
    const auto t0 = Clock::now();
    auto next = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
    auto last_save = t0;
    double last_dt_s = period_s;
    auto last_cycle = t0;
    bool was_stale = false, arrived = false, estopped = false;
    while (!app::g_stop_requested) {
      const auto now = Clock::now();
      if (now < next) {
        const int wait_ms = static_cast<int>(std::chrono::duration<double, std::milli>(next - now).count());
        bus.handle(std::max(1, std::min(wait_ms, 20)));
        continue;
      }
      // --- one control cycle ---
      ++cycles;
      last_dt_s = std::chrono::duration<double>(now - last_cycle).count();
      last_cycle = now;
      if (now - next > std::chrono::duration<double>(period_s)) ++late_wakeups;
      next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
      if (next < now) next = now;

      const bool stale = node.check_inputs();
      // Zero while the inputs are stale or the latest plan is (SLAM or the planner stuck).
      nav::Twist want;
      if (!stale && wish && std::chrono::duration<double>(now - wish_time).count() <= cfg.stale_timeout_s)
        want = {wish->v_mps, wish->omega_radps};
      // Arrived: stand still until a new goal comes.
      const auto& pose = node.planner().last_pose();
      const auto& goal = node.planner().goal();
      if (pose && goal) {
        const bool at = std::hypot(pose->x_m - goal->x_m, pose->y_m - goal->y_m) <= cfg.goal_tolerance_m;
        if (at && !arrived) {
          publish_event(bus, cfg.channels.event, activeslam::episode_event_t::GOAL, "arrived at the goal", static_cast<std::int32_t>(cycles));
          if (!quiet) std::cerr << "activeslam_robot: arrived at the goal\n";
        }
        arrived = at;
        if (at) want = {};
      }
      std::vector<Vec2> pts;
      if (const auto& s = node.planner().last_scan()) pts = sensors::scan_points(bus::from_lcm(*s), cfg.X_RL);
      nav::SafetyResult r = stale ? nav::SafetyResult{} : safety.filter(want, pts, last_dt_s);
      if (stale) safety.reset();
      if (stale != was_stale) {
        publish_event(bus, cfg.channels.event, stale ? activeslam::episode_event_t::STALE_INPUT : activeslam::episode_event_t::RESUMED,
                      stale ? "SCAN or ODOM older than " + std::to_string(cfg.stale_timeout_s) + " s: zero velocity"
                            : "fresh SCAN and ODOM again",
                      static_cast<std::int32_t>(cycles));
        was_stale = stale;
      }
      if (r.stopped && !estopped) {
        ++stops;
        publish_event(bus, cfg.channels.event, activeslam::episode_event_t::EMERGENCY_STOP, r.reason, static_cast<std::int32_t>(cycles));
        if (!quiet) std::cerr << "activeslam_robot: stop: " << r.reason << '\n';
      }
      estopped = r.stopped;
      activeslam::velocity_command_t cmd;
      cmd.utime = wall_utime();
      cmd.v_mps = r.twist.v_mps;
      cmd.omega_radps = r.twist.omega_radps;
      bus.publish(cfg.channels.cmd_vel, cmd);

      if (seconds_since(last_save) >= cfg.map_save_period_s) {
        last_save = Clock::now();
        try {
          save_map(node, cfg.map_dir);
        } catch (const std::exception& e) {
          std::cerr << "activeslam_robot: saving the map failed (keeps running): " << e.what() << '\n';
        }
      }
      if (max_s > 0 && seconds_since(t0) > max_s) break;
    }

    // Leave the robot standing, then keep what was mapped.
    activeslam::velocity_command_t stop;
    stop.utime = wall_utime();
    stop.v_mps = stop.omega_radps = 0.0;
    bus.publish(cfg.channels.cmd_vel, stop);
    save_map(node, cfg.map_dir);
    publish_event(bus, cfg.channels.event, activeslam::episode_event_t::SHUTDOWN, "map saved to " + cfg.map_dir,
                  static_cast<std::int32_t>(cycles));
    bus.publish(cfg.channels.cmd_vel, stop);  // the last word, after everything else
    std::cout << "activeslam_robot: " << cycles << " control cycles, " << latency_ms.size()
              << " decisions; latency median " << app::median(latency_ms) << " ms, p99 "
              << app::percentile(latency_ms, 0.99) << " ms; " << overruns << " over the "
              << period_s * 1e3 << " ms period, " << late_wakeups << " late wake-ups; " << stops
              << " emergency stops; " << bus.total_dropped() << " bad messages dropped, "
              << node.slam().initial_poses_ignored() << " INITIAL_POSE ignored; map in "
              << cfg.map_dir << '\n';
  } catch (const std::exception& e) {
    std::cerr << "activeslam_robot: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
