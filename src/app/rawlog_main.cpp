// activeslam_rawlog: runs the SLAM component on an MRPT rawlog dataset or a ROS bag (real or
// simulated robot data recorded by others) and writes the map, the trajectories and their
// figures.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "activeslam/bus/ros_import.hpp"
#include "activeslam/node/mover_filter.hpp"
#include "activeslam/node/nav_node.hpp"
#include "activeslam/report/metrics.hpp"
#include "activeslam/report/outputs.hpp"
#include "activeslam/slam/rawlog.hpp"
#include "activeslam/slam/rbpf_slam.hpp"

using namespace activeslam;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_rawlog: FastSLAM on an MRPT rawlog or a ROS bag"};
  std::string rawlog_path, bag_path, out_dir, gt_path, slam_config;
  std::uint64_t seed = 1;
  double max_range_m = 0.0;
  std::size_t max_scans = 0;
  bus::RosImportParams ros;
  std::vector<double> lidar_mount;
  cli.add_option("--rawlog", rawlog_path, "MRPT rawlog file");
  auto* bag_opt = cli.add_option("--bag", bag_path,
                                 "ROS 1 bag, MCAP file or rosbag2 folder (docs/ros.md)");
  cli.add_option("--scan-topic", ros.scan_topic, "with --bag: the sensor_msgs/LaserScan topic")
      ->capture_default_str()->needs(bag_opt);
  cli.add_option("--odom-topic", ros.odom_topic, "with --bag: the nav_msgs/Odometry topic")
      ->capture_default_str()->needs(bag_opt);
  cli.add_option("--initial-pose-topic", ros.initial_pose_topic,
                 "with --bag: where the robot starts (PoseWithCovarianceStamped; absent: the origin)")
      ->capture_default_str()->needs(bag_opt);
  cli.add_option("--gt-topic", ros.ground_truth_topic,
                 "with --bag: ground truth (nav_msgs/Odometry in map; optional, --gt overrides)")
      ->capture_default_str()->needs(bag_opt);
  cli.add_option("--lidar-mount", lidar_mount,
                 "with --bag: the laser in base_link, X,Y,YAW (m, m, rad), when the bag's /tf "
                 "and /tf_static do not give it")
      ->delimiter(',')->expected(3)->needs(bag_opt);
  cli.add_option("--out", out_dir, "output folder")->required();
  cli.add_option("--gt", gt_path, "ground truth 'timestamp x y yaw' (default: RAWLOG.GT.txt if present)");
  cli.add_option("--slam-config", slam_config, "particle filter settings (YAML, docs/slam.md)");
  cli.add_option("--seed", seed, "seed of the particle filter")->capture_default_str();
  cli.add_option("--max-range", max_range_m, "use returns up to this range, m (0: the sensor's own)")
      ->capture_default_str();
  cli.add_option("--max-scans", max_scans, "use only the first N scans (0: all)");
  CLI11_PARSE(cli, argc, argv);
  if (rawlog_path.empty() == bag_path.empty()) {
    std::cerr << "activeslam_rawlog: give one input, --rawlog FILE or --bag FILE\n";
    return 2;
  }
  if (!lidar_mount.empty()) ros.lidar_mount = Pose2{lidar_mount[0], lidar_mount[1], lidar_mount[2]};

  slam::Rawlog log;
  slam::RbpfParams params;
  if (!rawlog_path.empty()) {
    // Recorded datasets step farther between scans than the 0.2 s control period, their
    // odometry is worse than the simulated Turtlebot's, and nobody plans on the map while it
    // is built: the scan matching and map insertion of MRPT's own rbpf-slam configurations,
    // and twice the particles (docs/slam.md says how the count was chosen). A bag keeps the
    // settings activeslam_run and activeslam_robot use on the Turtlebot.
    params.particles = 60;
    params.max_step_translation_m = 3.0;
    params.max_step_rotation_rad = 3.0;
    params.icp_threshold_dist_m = 1.0;
    params.icp_threshold_ang_rad = 5.0 * kPi / 180;
    params.icp_max_iterations = 60;
    params.icp_decimation = 5;
    params.insert_lin_m = 2.0;
    params.insert_ang_rad = 30.0 * kPi / 180;
  }
  std::vector<std::pair<double, Pose2>> gt;
  Pose2 X_MR_start{};  // MRPT's datasets start at the origin
  bus::RosImport imported;
  const std::string input = rawlog_path.empty() ? bag_path : rawlog_path;
  try {
    if (!slam_config.empty()) params = slam::load_rbpf_params(slam_config, params);
    if (!rawlog_path.empty()) {
      log = slam::read_rawlog_guarded(rawlog_path);
      if (gt_path.empty() && fs::exists(rawlog_path + ".GT.txt")) gt_path = rawlog_path + ".GT.txt";
    } else {
      imported = bus::import_bag(interop::read_bag(bag_path), ros);
      log = imported.log;
      if (imported.X_MR_start) X_MR_start = *imported.X_MR_start;
      if (gt_path.empty() && !imported.ground_truth.empty()) {
        gt = imported.ground_truth;
        gt_path = bag_path + ":" + ros.ground_truth_topic;
      }
    }
    if (!gt_path.empty() && gt.empty()) gt = slam::read_ground_truth_txt(gt_path);
    if (!gt_path.empty()) slam::check_ground_truth_covers(log, gt, gt_path);
    fs::create_directories(out_dir);
  } catch (const std::exception& e) {
    std::cerr << "activeslam_rawlog: " << e.what() << '\n';
    return 2;
  }
  if (max_scans > 0 && log.steps.size() > max_scans) log.steps.resize(max_scans);
  params.X_RL = log.X_RL;
  if (max_range_m <= 0.0) max_range_m = log.steps.front().scan.range_max_m;
  params.max_insert_distance_m = max_range_m;

  const auto t0 = std::chrono::steady_clock::now();
  slam::RbpfSlam slam(params, seed);
  slam.initialize(X_MR_start);
  // A bag is given to the filter as activeslam_run and activeslam_robot give it their scans:
  // without what may walk, tracked on the map as MAP carries it.
  const bool without_movers = !bag_path.empty();
  node::MoverFilter movers(params.X_RL);
  movers.restart(X_MR_start);
  std::vector<std::int64_t> utime;
  std::vector<Pose2> odom;
  for (const auto& st : log.steps) {
    sensors::LaserScan scan = st.scan;
    for (auto& r : scan.ranges_m)
      if (r > max_range_m) r = std::numeric_limits<float>::infinity();
    if (without_movers) scan = movers.filter(scan, st.odom);
    movers.estimated(slam.update(scan, st.odom).X_MR, st.odom);
    if (without_movers) movers.refresh_map(slam, st.odom.utime, node::NavParams{}.map_rate_hz);
    utime.push_back(st.odom.utime);
    // A bag's odometry frame starts wherever the driver began; drawn from the start pose,
    // the odometry trajectory shares the map frame with SLAM's and the ground truth.
    odom.push_back(bag_path.empty() ? st.odom.X_OR
                                    : X_MR_start * (log.steps.front().odom.X_OR.inverse() * st.odom.X_OR));
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto traj = slam.most_likely_trajectory();
  std::vector<Pose2> est;
  for (const auto& [t, p] : traj) est.push_back(p);
  // Ground truth at the scan times (nearest stamp).
  std::vector<Pose2> gt_at;
  double ate = 0.0, odom_ate = 0.0;
  if (!gt.empty()) {
    size_t j = 0;
    for (size_t k = 0; k < utime.size(); ++k) {
      const double t = (log.first_utime + utime[k]) * 1e-6;
      while (j + 1 < gt.size() && std::fabs(gt[j + 1].first - t) <= std::fabs(gt[j].first - t)) ++j;
      gt_at.push_back(gt[j].second);
    }
    ate = report::position_rmse_m(est, gt_at);
    odom_ate = report::position_rmse_m(odom, gt_at);
  }
  const Pose2 last = est.back();
  std::vector<double> fits;
  for (double f : slam.stats().scan_fit)
    if (std::isfinite(f)) fits.push_back(f);
  try {
    report::write_tum(out_dir + "/trajectory_slam.tum", utime, est);
    report::write_tum(out_dir + "/trajectory_odom.tum", utime, odom);
    if (!gt_at.empty()) report::write_tum(out_dir + "/trajectory_gt.tum", utime, gt_at);
    if (auto m = slam.map()) report::write_map(out_dir, *m);
    nlohmann::json j = {
        {rawlog_path.empty() ? "bag" : "rawlog", input},
        {"first_utime", log.first_utime},
        {"format", log.format},
        {"scans", log.steps.size()},
        {"particles", params.particles},
        {"filter_updates", slam.stats().filter_updates},
        {"path_poses", slam.stats().filter_updates + 1},
        {"rejected_scans", slam.stats().rejected_scans},
        {"odometry_jumps", slam.stats().odometry_jumps},
        {"final_pose", {{"x_m", last.x}, {"y_m", last.y}, {"yaw_deg", last.yaw * 180 / kPi}}},
        {"final_odometry", {{"x_m", odom.back().x}, {"y_m", odom.back().y},
                            {"yaw_deg", odom.back().yaw * 180 / kPi}}},
        {"slam_update_ms_median", report::median(slam.stats().update_ms)},
        {"max_range_m", max_range_m},
        {"range_noise_std_m", slam.stats().range_noise_std_m},
        {"gated_particles", slam.stats().gated_particles},
        {"grid_limit_skips", slam.stats().grid_limit_skips},
        {"scan_fit_median", report::median(fits)},
        {"scan_fit", slam.stats().scan_fit},
        {"divergence", {{"detected", slam.stats().divergences > 0},
                        {"times", slam.stats().divergences},
                        {"first_utime", slam.stats().first_divergence_utime}}},
        {"wall_time_s", wall_s},
    };
    if (!bag_path.empty()) {
      j["scan_topic"] = ros.scan_topic;
      j["odom_topic"] = ros.odom_topic;
      j["scans_on_topic"] = imported.scans;
      j["scans_without_odometry"] = imported.scans_unpaired;
      j["lidar_mount"] = {{"x_m", log.X_RL.x}, {"y_m", log.X_RL.y}, {"yaw_rad", log.X_RL.yaw},
                          {"from", imported.mount_from_tf ? "tf" : "--lidar-mount"}};
      j["start_pose"] = {{"x_m", X_MR_start.x}, {"y_m", X_MR_start.y}, {"yaw_rad", X_MR_start.yaw},
                         {"from", imported.X_MR_start ? ros.initial_pose_topic : "origin"}};
    }
    if (!gt_at.empty()) {
      j["ground_truth"] = gt_path;
      j["ate_rmse_m"] = ate;
      j["odom_ate_rmse_m"] = odom_ate;
    }
    std::ofstream(out_dir + "/metrics.json") << j.dump(2) << '\n';
    std::cout << input << ": " << log.steps.size() << " scans, "
              << slam.stats().filter_updates << " filter updates; final pose (" << last.x << ", "
              << last.y << ", " << last.yaw * 180 / kPi << " deg)";
    if (!gt_at.empty()) std::cout << "; ATE RMSE " << ate << " m (odometry " << odom_ate << " m)";
    std::cout << "\noutputs: " << out_dir << '\n';
  } catch (const std::exception& e) {
    std::cerr << "activeslam_rawlog: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
