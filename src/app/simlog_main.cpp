// activeslam_simlog: a simulated MRPT rawlog with its ground truth. Drives the simulated
// robot in-process along a route of waypoints (pure pursuit on the true pose), records every
// control step's scan and odometry, and writes FILE (actions-observations, MRPT's own
// serialization) and FILE.GT.txt ("timestamp_s x y yaw" in the start's frame, as MRPT's
// datasets have it).

#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>
#include <limits>

#include "activeslam/app/cli.hpp"
#include "activeslam/sim/route.hpp"
#include "activeslam/sim/simulator.hpp"
#include "activeslam/slam/rawlog.hpp"

using namespace activeslam;

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_simlog: a simulated MRPT rawlog with ground truth"};
  std::string world_arg, route_arg, out_path;
  std::uint64_t seed = 1;
  double range_noise_m = -1, angle_noise_rad = -1, odom_noise_scale = 1.0;
  double start_time_s = 1577836800.0;  // 2020-01-01T00:00:00Z: any fixed instant > 0
  bool quiet = false;
  cli.add_option("--world", world_arg, "world file or name in worlds/")->required();
  cli.add_option("--route", route_arg,
                 "route file (YAML: waypoints: [[x, y], ...]) or the waypoints inline, "
                 "\"[[x, y], ...]\" (world frame, m)")
      ->required();
  cli.add_option("--rawlog", out_path, "the rawlog to write; FILE.GT.txt goes beside it")
      ->required();
  cli.add_option("--seed", seed, "seed of every random source")->capture_default_str();
  cli.add_option("--range-noise-m", range_noise_m,
                 "lidar range noise std, m (default: the world's lidar.noise_std_m)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--angle-noise-rad", angle_noise_rad,
                 "lidar beam angle noise std, rad (default: the world's lidar.angle_noise_std_rad)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--odom-noise-scale", odom_noise_scale,
                 "multiplies the world's odometry alphas")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--start-time-s", start_time_s,
                 "timestamp of the first scan, s since the Unix epoch")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cli.add_flag("--quiet", quiet, "no summary");
  CLI11_PARSE(cli, argc, argv);

  const auto loaded = app::load_world_or_report(world_arg, "activeslam_simlog");
  if (!loaded) return 2;
  sim::WorldSpec world = *loaded;
  if (range_noise_m >= 0) world.lidar.noise_std_m = range_noise_m;
  if (angle_noise_rad >= 0) world.lidar.angle_noise_std_rad = angle_noise_rad;
  for (double& a : world.odometry.alpha) a *= odom_noise_scale;

  sim::Route route;
  try {
    route = sim::load_route(route_arg);
  } catch (const ConfigError& e) {
    std::cerr << "activeslam_simlog: invalid route: " << e.what() << '\n';
    return 2;
  }
  // The route's own timeouts end the drive; the episode's max_steps must not come first.
  const double steps_per_waypoint = std::ceil(route.follower.waypoint_timeout_s / world.dt_s) + 1;
  world.max_steps = static_cast<int>(std::min<double>(
      std::numeric_limits<int>::max(), steps_per_waypoint * route.waypoints.size() + 1));

  slam::Rawlog log;
  log.path = out_path;
  log.format = "actions-observations";
  log.X_RL = world.lidar.X_RL;
  log.first_utime = static_cast<std::int64_t>(std::llround(start_time_s * 1e6));
  std::vector<std::pair<std::int64_t, Pose2>> gt;
  double driven_m = 0.0;
  try {
    sim::Simulator sim(world, seed);
    const Pose2 X_W0 = sim.ground_truth().X_WR;  // the ground truth's frame: the start
    Pose2 last = X_W0;
    auto record = [&] {
      const auto& truth = sim.ground_truth();
      slam::RawlogStep st;
      st.scan = sim.scan();
      st.odom = sim.odometry();
      log.steps.push_back(std::move(st));
      gt.push_back({log.first_utime + truth.utime, X_W0.inverse() * truth.X_WR});
      driven_m += std::hypot(truth.X_WR.x - last.x, truth.X_WR.y - last.y);
      last = truth.X_WR;
    };
    record();  // the scan at the start, before any motion
    sim::drive_route(sim, route, record);
    slam::RawlogWriteParams wp;
    wp.range_std_m = world.lidar.noise_std_m;
    slam::write_rawlog(out_path, log, wp);
    slam::write_ground_truth_txt(out_path + ".GT.txt", gt);
  } catch (const std::exception& e) {
    std::cerr << "activeslam_simlog: " << e.what() << '\n';
    return 1;
  }
  if (!quiet) {
    const Pose2& odom = log.steps.back().odom.X_OR;
    const Pose2& truth = gt.back().second;
    std::cout << out_path << ": " << world.name << " seed " << seed << ", " << log.steps.size()
              << " scans over " << driven_m << " m and "
              << (log.steps.back().scan.utime * 1e-6) << " s; odometry ends "
              << std::hypot(odom.x - truth.x, odom.y - truth.y) << " m from the truth\n";
  }
  return 0;
}
