// activeslam_run: the main job. Loads a world and drives the simulated Turtlebot2 to the goal
// with FastSLAM and the chosen planner in lock-step on the in-process bus, then writes the
// run's outputs (metrics, trajectories, maps, plots, the LCM log).

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "activeslam/app/cli.hpp"
#include "activeslam/app/explore_metrics.hpp"
#include "activeslam/bus/ros_export.hpp"
#include "activeslam/node/episode.hpp"
#include "activeslam/report/live_view.hpp"
#include "activeslam/report/map_quality.hpp"
#include "activeslam/report/outputs.hpp"
#include "activeslam/common/hash.hpp"
#include "activeslam/nav/planner.hpp"
#include "activeslam/policy/q_policy.hpp"
#include "activeslam/sim/world_io.hpp"

namespace fs = std::filesystem;
using namespace activeslam;

namespace {

std::string default_out_dir(const std::string& world, std::uint64_t seed) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return "runs/" + world + "-seed" + std::to_string(seed) + "-" + stamp;
}

// "0.4 m/s, +pi/6": an action as actions.png's legend writes it.
std::string action_label(const policy::Action& a) {
  char buf[48];
  std::string w = "0";
  if (std::abs(a.omega_radps) > 1e-12) {
    std::snprintf(buf, sizeof buf, "%+.2f", a.omega_radps);
    w = buf;
    for (int k = 1; k <= 24; ++k)
      if (std::abs(k * std::abs(a.omega_radps) - kPi) < 1e-9) {
        w = std::string(a.omega_radps > 0 ? "+" : "-") + "pi" + (k > 1 ? "/" + std::to_string(k) : "");
        break;
      }
  }
  std::snprintf(buf, sizeof buf, "%.1f m/s, ", a.v_mps);
  return buf + w;
}

// actions.png's legend: the table of the network that drives when it is not the paper's
// (empty: the paper's ten, which the other modes and the hybrid mode's path follower use).
std::vector<std::string> action_labels(const nav::PlannerParams& p) {
  const nav::PlannerMode mode = p.mode == nav::PlannerMode::kExplore ? p.explore.drive : p.mode;
  if (mode != nav::PlannerMode::kD3qn && mode != nav::PlannerMode::kHybrid) return {};
  const std::string model = p.model.empty() ? nav::default_model(mode, p.sensor) : p.model;
  const policy::ModelCard card = policy::load_model_card(policy::card_path_for(model));
  std::vector<std::string> labels;
  if (card.action_set != policy::ActionSet::kPaper)
    for (const auto& a : card.actions) labels.push_back(action_label(a));
  return labels;
}

}  // namespace

// The argument that makes this program the display probe of --view, and nothing else.
constexpr char kProbeWindow[] = "--probe-window";

int main(int argc, char** argv) {
  // The display probe of --view (below), in a process of its own: exit 0 when a window opens.
  // _Exit: Qt's leftovers are not this program's leaks, and nothing else ran to flush.
  if (argc == 2 && std::string(argv[1]) == kProbeWindow) std::_Exit(report::can_open_window() ? 0 : 1);
  CLI::App cli{"activeslam_run: drive a simulated Turtlebot2 to the goal of a world"};
  std::string world_arg, out_dir, mirror_url;
  std::uint64_t seed = 1;
  int max_steps = 0;
  bool validate = false, quiet = false, no_log = false;
  cli.add_option("--world", world_arg,
                 "world file, or a name in the project's worlds/ folder (four_static.yaml)")
      ->required();
  cli.add_flag("--validate", validate, "check the world file and exit (0 when valid)");
  cli.add_option("--seed", seed, "seed of every random source of the run")->capture_default_str();
  cli.add_option("--max-steps", max_steps, "override the world's max_steps")
      ->check(CLI::PositiveNumber);
  cli.add_option("--out", out_dir, "output folder (default runs/<world>-seed<N>-<time>)");
  cli.add_flag("--quiet", quiet, "no progress line or summary");
  bool realtime = false, view = false;
  std::string view_snapshot;
  cli.add_flag("--realtime", realtime, "pace the run at wall-clock speed (default: as fast as possible)");
  cli.add_flag("--view", view, "a live window: the map as it grows, the scan, the robot, its path, "
                               "the goal and the mode (needs a display; xvfb-run works)");
  cli.add_option("--view-snapshot", view_snapshot, "with --view: save the last frame to this PNG");
  node::NavParams nav;  // the world's settings are filled in once it is read
  app::NavOptions nav_options;
  nav_options.add_to(cli, nav, /*with_seed=*/false);  // --seed seeds the whole run
  cli.add_flag("--no-log", no_log, "do not record run.lcmlog (recorded by default)");
  bool mcap = false;
  cli.add_flag("--mcap", mcap, "also write run.mcap: the log as ROS 2 messages (docs/ros.md)")
      ->excludes("--no-log");
  double coverage_target = 0.0;
  cli.add_option("--coverage-target", coverage_target,
                 "explore: also end once the map covers this fraction of the reachable free area "
                 "(measured against the world file; default: when no reachable frontier is left)")
      ->check(CLI::Range(0.0, 1.0));
  cli.add_option("--lcm-url", mirror_url,
                 "the components talk in-process (memq://, lock-step); also publish all their "
                 "traffic on this URL, e.g. to watch with lcm-spy (default: none)");
  CLI11_PARSE(cli, argc, argv);

  const auto loaded = app::load_world_or_report(world_arg, "activeslam_run");
  if (!loaded) return 2;
  sim::WorldSpec world = *loaded;
  // Which modes a world can run: the goal modes need its goal.
  if (nav::needs_goal(nav.planner.mode) && !world.has_goal) {
    std::cerr << "activeslam_run: invalid world: " << world.source << ": goal: missing, and --mode "
              << nav::to_string(nav.planner.mode) << " drives to it (--mode explore needs none)\n";
    return 2;
  }
  if (validate) {
    if (!quiet)
      std::cout << world.source << ": valid (" << world.obstacles.size() << " obstacles, room "
                << world.room.width_m << " x " << world.room.height_m << " m)\n";
    return 0;
  }
  if (max_steps > 0) world.max_steps = max_steps;

  nav.seed = seed;
  nav = node::nav_params_for(world, nav);
  if (!nav_options.apply(nav, "activeslam_run")) return 2;
  if (view) {
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display) {
      std::cerr << "activeslam_run: --view needs a display and DISPLAY is not set (run under "
                   "xvfb-run for a virtual one)\n";
      return 2;
    }
    // Qt aborts the process when it cannot reach the display: try in a child first. The child
    // is this program run afresh (kProbeWindow), not a fork: this process already has threads
    // (OpenCV's), and a forked child can inherit a lock one of them held - the allocator's -
    // and wait on it for ever.
    posix_spawn_file_actions_t quiet_stderr;
    posix_spawn_file_actions_init(&quiet_stderr);
    posix_spawn_file_actions_addopen(&quiet_stderr, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    char arg0[] = "activeslam_run";
    char arg1[sizeof kProbeWindow];
    std::memcpy(arg1, kProbeWindow, sizeof kProbeWindow);
    char* probe_argv[] = {arg0, arg1, nullptr};
    pid_t pid = -1;
    const int spawned = posix_spawn(&pid, "/proc/self/exe", &quiet_stderr, nullptr, probe_argv, environ);
    posix_spawn_file_actions_destroy(&quiet_stderr);
    int status = 0;
    if (spawned != 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::cerr << "activeslam_run: --view cannot open a window on DISPLAY=" << display
                << " (is an X server running there? xvfb-run gives a virtual one)\n";
      return 2;
    }
  }

  const bool tty = isatty(STDERR_FILENO);
  auto progress = [&](const sim::Simulator& s, const node::EpisodeRecord& r) {
    if (quiet || (!tty && r.steps % 50 != 0)) return;
    const auto& p = s.ground_truth().X_WR;
    std::fprintf(stderr, "%sstep %4d  t %6.1f s  to goal %5.2f m  mode %-12s%s",
                 tty ? "\r" : "", r.steps, s.last_result().t_s,
                 world.has_goal ? distance({p.x, p.y}, world.goal.position) : 0.0,
                 r.modes.empty() ? "-" : r.modes.back().c_str(), tty ? "" : "\n");
  };

  if (out_dir.empty()) out_dir = default_out_dir(world.name, seed);
  try {
    fs::create_directories(out_dir);
  } catch (const std::exception& e) {
    std::cerr << "activeslam_run: cannot create the output folder " << out_dir << ": " << e.what()
              << '\n';
    return 1;
  }
  node::LockstepOptions options;
  std::unique_ptr<report::LiveView> live;
  if (view) {
    options.on_bus = [&](bus::Bus& b) { live = std::make_unique<report::LiveView>(b, world, view_snapshot); };
  }
  options.observer = [&](const sim::Simulator& s, const node::EpisodeRecord& r) {
    progress(s, r);
    if (live) live->draw(r.steps, s.last_result().t_s);
  };
  // Camera mode: a few frames as the planner saw them, for camera.png.
  std::vector<report::CameraSnapshot> snapshots;
  if (nav.planner.sensor == sensors::SensorKind::kCamera)
    options.on_camera = [&](int step, const sensors::CameraFrame& f, const std::vector<float>& predicted) {
      if (snapshots.size() >= 4 || step % 20 != 5) return;
      snapshots.push_back({step, f.width_px, f.height_px, f.rgb, f.depth_m, predicted});
    };
  options.realtime = realtime;
  options.mirror_url = mirror_url;
  options.nav = nav;
  options.stop_at_coverage = coverage_target;
  if (!no_log) options.log_path = (fs::path(out_dir) / "run.lcmlog").string();

  node::EpisodeRecord rec;
  try {
    rec = node::run_lockstep_episode(world, seed, options);
  } catch (const std::exception& e) {
    std::cerr << "\nactiveslam_run: " << e.what() << '\n';
    return 1;
  }
  if (!quiet && tty) std::fprintf(stderr, "\n");
  if (live) live->save_snapshot();

  try {
    report::write_tum((fs::path(out_dir) / "trajectory_gt.tum").string(), rec.utime, rec.X_WR_true);
    report::write_tum((fs::path(out_dir) / "trajectory_odom.tum").string(), rec.utime, rec.X_WR_odom);
    report::write_tum((fs::path(out_dir) / "trajectory_slam.tum").string(), rec.est_utime,
                   rec.X_WR_slam);
    report::write_trajectory_png((fs::path(out_dir) / "trajectory.png").string(), world,
                              rec.map ? &*rec.map : nullptr, rec.X_WR_true, rec.X_WR_slam);
    report::write_actions_png((fs::path(out_dir) / "actions.png").string(), rec.actions, rec.modes,
                           world.dt_s, action_labels(nav.planner));
    if (!snapshots.empty()) report::write_camera_png((fs::path(out_dir) / "camera.png").string(), snapshots);
    const bool explore = nav.planner.mode == nav::PlannerMode::kExplore;
    if (explore) {
      std::vector<double> t, cov, prec;
      for (const auto& c : rec.coverage) {
        t.push_back(c.t_s);
        cov.push_back(c.coverage);
        prec.push_back(c.precision);
      }
      report::write_coverage_png((fs::path(out_dir) / "coverage.png").string(), t, cov, prec, coverage_target);
    }
    report::MapQuality mq;
    if (rec.map) {
      report::write_map(out_dir, *rec.map);
      mq = report::evaluate_map(*rec.map, world, rec.X_WR_true, world.lidar.beams);
    }
    nlohmann::json m = {
        {"world", world.name},
        {"world_file", world.source},
        {"seed", seed},
        {"mode", nav::to_string(nav.planner.mode)},
        {"sensor", sensors::to_string(nav.planner.sensor)},
        {"model", !nav.planner.model.empty() ? nav.planner.model
                                             : nav::default_model(nav.planner.mode, nav.planner.sensor)},
        {"outcome", sim::to_string(rec.outcome)},
        {"collided_with", rec.collided_with},
        {"steps", rec.steps},
        {"sim_time_s", rec.sim_time_s},
        {"wall_time_s", rec.wall_time_s},
        {"real_time_factor", rec.wall_time_s > 0 ? rec.sim_time_s / rec.wall_time_s : 0.0},
        {"path_length_m", rec.path_length_m},
        {"min_clearance_m", rec.min_clearance_m},
        {"final_goal_distance_m", rec.final_goal_distance_m},
        {"odom_final_error_m", rec.odom_final_error_m},
        {"trajectory_hash", hex64(rec.trajectory_hash)},
        {"estimator", rec.estimator},
        {"ate_rmse_m", rec.ate_rmse_m},
        {"ate_online_rmse_m", rec.ate_online_rmse_m},
        {"odom_ate_rmse_m", rec.odom_ate_rmse_m},
        {"slam_update_ms_median", rec.slam_update_ms_median},
        {"slam_divergences", rec.slam_divergences},
        {"slam_gated_particles", rec.slam_gated_particles},
        {"policy_forward_us_median", rec.policy_forward_us_median},
        {"final_pose_error_m", rec.final_pose_error_m},
        {"map_precision", mq.precision},
        {"map_recall", mq.recall},
        {"map_coverage", mq.coverage},
    };
    if (explore) {
      m.update(app::explore_metrics(rec));
      m["explore_strategy"] = nav::to_string(nav.planner.explore.explorer.strategy);
      m["explore_drive"] = nav::to_string(nav.planner.explore.drive);
      m["model"] = nav.planner.model.empty() ? nav::default_model(nav.planner.explore.drive, nav.planner.sensor)
                                             : nav.planner.model;
      m["explore_viewpoints"] = rec.explore_choices;
    }
    std::ofstream(fs::path(out_dir) / "metrics.json") << m.dump(2) << '\n';
    if (mcap)
      bus::export_mcap(bus::read_log(options.log_path), (fs::path(out_dir) / "run.mcap").string(),
                       {world.lidar.X_RL, 1 << 20});
  } catch (const std::exception& e) {
    std::cerr << "activeslam_run: cannot write outputs to " << out_dir << ": " << e.what() << '\n';
    return 1;
  }

  if (!quiet) {
    std::cout << world.name << " seed " << seed << ": "
              << (rec.explored ? "explored" : sim::to_string(rec.outcome));
    if (!rec.collided_with.empty()) std::cout << " with " << rec.collided_with;
    std::cout << std::fixed << std::setprecision(2) << " after " << rec.steps << " steps ("
              << rec.sim_time_s << " s simulated, " << std::setprecision(3) << rec.wall_time_s
              << " s wall), path " << std::setprecision(2) << rec.path_length_m
              << " m, min clearance " << rec.min_clearance_m << " m, odometry drift "
              << rec.odom_final_error_m << " m\n"
              << "estimator " << rec.estimator << ": ATE RMSE " << std::setprecision(3)
              << rec.ate_rmse_m << " m (online " << rec.ate_online_rmse_m << " m, odometry alone "
              << rec.odom_ate_rmse_m << " m), filter update median "
              << rec.slam_update_ms_median << " ms\n"
              << "outputs: " << out_dir << '\n';
  }
  return 0;
}
