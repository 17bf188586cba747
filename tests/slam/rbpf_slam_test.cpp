// The FastSLAM component: accuracy on the paper's worlds, robustness to bad input,
// determinism, settings and rawlogs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include <sys/stat.h>
#include <unistd.h>

#include "activeslam/node/episode.hpp"
#include "activeslam/report/map_quality.hpp"
#include "activeslam/nav/goal_seeker.hpp"
#include "activeslam/sim/simulator.hpp"
#include "activeslam/sim/world_io.hpp"
#include "activeslam/slam/rawlog.hpp"
#include "activeslam/slam/rbpf_slam.hpp"

namespace activeslam::slam {
namespace {

sim::WorldSpec world(const char* name) {
  return sim::load_world_file(sim::resolve_world_path(name));
}

TEST(RbpfSlam, BeatsOdometryAndMapsThePaperWorlds) {
  for (const char* name : {"two_static", "four_static", "dynamic"}) {
    const sim::WorldSpec w = world(name);
    const node::EpisodeRecord r = node::run_direct_episode(w, 1, slam::EstimatorKind::kRbpf);
    EXPECT_EQ(r.outcome, sim::Outcome::kGoal) << name;
    EXPECT_LE(r.ate_rmse_m, 0.05) << name;
    EXPECT_LE(3.0 * r.ate_rmse_m, r.odom_ate_rmse_m) << name;
    ASSERT_TRUE(r.map.has_value());
    const report::MapQuality q = report::evaluate_map(*r.map, w, r.X_WR_true, w.lidar.beams);
    EXPECT_GE(q.precision, 0.9) << name;
    EXPECT_GE(q.recall, 0.9) << name;
    EXPECT_GT(q.occupied_cells, 100) << name;
    // The evaluation can fail: the same map judged against another world does.
    const report::MapQuality wrong = report::evaluate_map(*r.map, world(std::string(name) == "two_static" ? "dynamic" : "two_static"),
                                                    r.X_WR_true, w.lidar.beams);
    EXPECT_LT(wrong.precision, 0.9) << name;
  }
}

TEST(RbpfSlam, SameSeedSameEstimates) {
  const sim::WorldSpec w = world("four_static");
  const auto a = node::run_direct_episode(w, 7, slam::EstimatorKind::kRbpf);
  const auto b = node::run_direct_episode(w, 7, slam::EstimatorKind::kRbpf);
  ASSERT_EQ(a.X_WR_est.size(), b.X_WR_est.size());
  for (size_t i = 0; i < a.X_WR_est.size(); ++i) {
    ASSERT_EQ(a.X_WR_est[i].x, b.X_WR_est[i].x) << i;
    ASSERT_EQ(a.X_WR_est[i].yaw, b.X_WR_est[i].yaw) << i;
  }
}

// Drives four_static with the goal seeker on the SLAM estimate, passing each step's scan
// and odometry through `corrupt` first. Returns the largest position error after step 20.
template <class F>
double run_with_faults(RbpfSlam& slam, F corrupt, std::uint64_t seed = 2) {
  const sim::WorldSpec w = world("four_static");
  sim::Simulator sim(w, seed);
  nav::GoalSeeker seeker;
  slam.initialize(w.robot.start);
  double worst = 0.0;
  for (int k = 0; !sim.last_result().done() && k < 200; ++k) {
    sensors::LaserScan scan = sim.scan();
    sensors::OdometryReading odom = sim.odometry();
    corrupt(k, scan, odom);
    const PoseEstimate e = slam.update(scan, odom);
    EXPECT_TRUE(std::isfinite(e.X_MR.x) && std::isfinite(e.X_MR.y) && std::isfinite(e.X_MR.yaw));
    for (double c : e.covariance) EXPECT_TRUE(std::isfinite(c));
    const Pose2& t = sim.ground_truth().X_WR;
    if (k > 20) worst = std::max(worst, std::hypot(e.X_MR.x - t.x, e.X_MR.y - t.y));
    const nav::Twist cmd = seeker.command(e.X_MR, w.goal.position, sim.scan());
    sim.step({cmd.v_mps, cmd.omega_radps});
  }
  return worst;
}

TEST(RbpfSlam, ScansWithNanInfOrTheWrongBeamCountAreNotUsed) {
  RbpfSlam slam(RbpfParams{}, 1);
  const double worst = run_with_faults(slam, [](int k, sensors::LaserScan& s, sensors::OdometryReading&) {
    if (k >= 10 && k < 14) std::fill(s.ranges_m.begin(), s.ranges_m.end(), std::nanf(""));
    if (k >= 20 && k < 24)
      std::fill(s.ranges_m.begin(), s.ranges_m.end(), std::numeric_limits<float>::infinity());
    if (k == 30) s.ranges_m.resize(180);  // a scan from another lidar
    if (k >= 40 && k < 44)  // half the beams NaN, in one block: still usable
      for (size_t i = 0; i < s.ranges_m.size() / 2; ++i) s.ranges_m[i] = std::nanf("");
    if (k == 50)  // every other beam NaN: exactly the beams the likelihood would read
      for (size_t i = 0; i < s.ranges_m.size(); i += 2) s.ranges_m[i] = std::nanf("");
  });
  EXPECT_EQ(slam.stats().rejected_scans, 10u);
  EXPECT_LT(worst, 0.1);
}

TEST(RbpfSlam, OdometryJumpsAreIgnoredAndSlipIsCorrectedByTheScans) {
  RbpfSlam slam(RbpfParams{}, 1);
  Pose2 offset{};
  const double worst = run_with_faults(slam, [&](int k, sensors::LaserScan&, sensors::OdometryReading& o) {
    if (k == 15) offset = offset * Pose2{3.0, -2.0, 1.0};  // a kidnapped odometry: 3.6 m jump
    if (k >= 30 && k < 35) offset = offset * Pose2{0.04, 0.0, 0.02};  // a slip burst
    o.X_OR = offset * o.X_OR;
  });
  EXPECT_EQ(slam.stats().odometry_jumps, 1u);
  EXPECT_LT(worst, 0.15);
}

TEST(RbpfSlam, TheDocumentedSettingsFileIsTheDefaults) {
  const RbpfParams d;
  const RbpfParams f = load_rbpf_params(ACTIVESLAM_WORLDS_DIR "/../docs/slam.yaml");
  EXPECT_EQ(f.particles, d.particles);
  EXPECT_EQ(f.algorithm, d.algorithm);
  EXPECT_EQ(f.resampling, d.resampling);
  EXPECT_DOUBLE_EQ(f.resolution_m, d.resolution_m);
  EXPECT_DOUBLE_EQ(f.localize_lin_m, d.localize_lin_m);
  EXPECT_DOUBLE_EQ(f.localize_ang_rad, d.localize_ang_rad);
  EXPECT_DOUBLE_EQ(f.insert_lin_m, d.insert_lin_m);
  EXPECT_DOUBLE_EQ(f.icp_threshold_dist_m, d.icp_threshold_dist_m);
  EXPECT_EQ(f.icp_decimation, d.icp_decimation);
  EXPECT_EQ(f.icp_refine_iterations, d.icp_refine_iterations);
  EXPECT_EQ(f.proposal, d.proposal);
  EXPECT_EQ(f.lf_decimation, d.lf_decimation);
  EXPECT_DOUBLE_EQ(f.lf_std_hit_m, d.lf_std_hit_m);
  EXPECT_DOUBLE_EQ(f.motion_xy_per_m, d.motion_xy_per_m);
  EXPECT_DOUBLE_EQ(f.max_step_translation_m, d.max_step_translation_m);
  EXPECT_DOUBLE_EQ(f.min_valid_fraction, d.min_valid_fraction);
  EXPECT_EQ(f.noise_from_scans, d.noise_from_scans);
  EXPECT_DOUBLE_EQ(f.gate_sigmas, d.gate_sigmas);
  EXPECT_DOUBLE_EQ(f.gate_min_xy_m, d.gate_min_xy_m);
  EXPECT_DOUBLE_EQ(f.gate_min_phi_rad, d.gate_min_phi_rad);
  EXPECT_DOUBLE_EQ(f.max_map_side_m, d.max_map_side_m);
  EXPECT_DOUBLE_EQ(f.fit_distance_m, d.fit_distance_m);
  EXPECT_DOUBLE_EQ(f.divergence_fit, d.divergence_fit);
  EXPECT_EQ(f.divergence_updates, d.divergence_updates);
}

TEST(RbpfSlam, SettingsAreStrict) {
  const RbpfParams d = parse_rbpf_params("", "empty.yaml");
  EXPECT_EQ(d.particles, 30);
  const RbpfParams p = parse_rbpf_params("particles: 12\nalgorithm: standard\n", "s.yaml");
  EXPECT_EQ(p.particles, 12);
  EXPECT_EQ(p.algorithm, FilterAlgorithm::kStandard);
  EXPECT_EQ(parse_rbpf_params("resampling: residual\n", "s.yaml").resampling, Resampling::kResidual);
  auto expect_error = [](const std::string& text, const std::string& needle) {
    try {
      parse_rbpf_params(text, "slam.yaml");
      FAIL() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("slam.yaml"), std::string::npos) << e.what();
    }
  };
  expect_error("particle: 10\n", "unknown key 'particle' - did you mean 'particles'?");
  expect_error("particles: 0\n", "particles");
  expect_error("algorithm: magic\n", "algorithm");
  expect_error("algorithm: magic\n", "expected optimal, standard or auxiliary");
  expect_error("resampling: stratifed\n", "expected multinomial, residual, stratified or systematic");
  expect_error("resolution_m: .nan\n", "resolution_m");
  expect_error("resample_ess: 2\n", "resample_ess");
  expect_error("icp_skip_covariance: maybe\n", "icp_skip_covariance");
  expect_error("proposal: gaussian\n", "expected scan or icp");
  EXPECT_EQ(parse_rbpf_params("proposal: icp\n", "s.yaml").proposal, Proposal::kIcp);
  expect_error("particles: [\n", "malformed YAML");
  EXPECT_THROW(load_rbpf_params("/nonexistent/slam.yaml"), ConfigError);
}

// What is not a settings file is refused by name, never read as an empty one (all defaults)
// or without end; a pipe is read like a file.
TEST(RbpfSlam, SettingsFileThatIsNoFileIsRefused) {
  auto expect_error = [](const std::string& path, const std::string& needle) {
    try {
      load_rbpf_params(path);
      FAIL() << "accepted: " << path;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  const auto dir = std::filesystem::temp_directory_path() /
                   ("activeslam_settings_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  expect_error(dir.string(), "a directory, where the SLAM settings file was expected");
  expect_error("/dev/zero", "larger than 1 MiB");
  const std::string big = (dir / "big.yaml").string();
  {
    std::ofstream f(big);
    for (int i = 0; i < 70000; ++i) f << "# a comment line, sixteen bytes\n";
  }
  expect_error(big, "larger than 1 MiB");
  const std::string fifo = (dir / "pipe.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&fifo] { std::ofstream(fifo) << "particles: 7\n"; });
  const RbpfParams p = load_rbpf_params(fifo);
  writer.join();
  EXPECT_EQ(p.particles, 7);
  std::filesystem::remove_all(dir);
}

const std::string kTelecom =
    "/usr/share/mrpt/datasets/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog";

TEST(Rawlog, ReadsMrptsRealRobotDataset) {
  const Rawlog log = read_rawlog(kTelecom);
  EXPECT_EQ(log.format, "actions-observations");
  EXPECT_EQ(log.steps.size(), 225u);
  EXPECT_GT(log.steps.front().scan.ranges_m.size(), 100u);
  EXPECT_GT(std::hypot(log.steps.back().odom.X_OR.x, log.steps.back().odom.X_OR.y), 10.0);
}

TEST(Rawlog, MissingTruncatedOrForeignFilesAreClearErrors) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string cut = (dir / "activeslam_cut.rawlog").string();
  {
    std::ifstream in(kTelecom, std::ios::binary);
    std::vector<char> bytes(100000);
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(cut, std::ios::binary).write(bytes.data(), in.gcount());
  }
  const std::string text = (dir / "activeslam_text.rawlog").string();
  std::ofstream(text) << "this is not a rawlog\n";
  const std::string empty = (dir / "activeslam_empty.rawlog").string();
  std::ofstream(empty).close();
  for (const auto& [path, needle] : std::vector<std::pair<std::string, std::string>>{
           {"/nonexistent/x.rawlog", "no such rawlog"},
           {cut, "truncated or corrupt"},
           {text, "not a rawlog"},
           {empty, "rawlog"},
           {dir.string(), "directory"}}) {
    try {
      read_rawlog(path);
      FAIL() << "accepted " << path;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(cut);
  std::filesystem::remove(text);
  std::filesystem::remove(empty);
  EXPECT_THROW(read_ground_truth_txt("/nonexistent/gt.txt"), ConfigError);
}

}  // namespace
}  // namespace activeslam::slam

namespace activeslam::slam {
namespace {

// A kidnapped robot: carried to another place, its odometry restarting there (a jump,
// ignored). The scans then do not fit the map; the filter must not run away with them.
TEST(RbpfSlam, AKidnappedRobotDoesNotMakeTheMapRunAway) {
  const sim::WorldSpec w = world("four_static");
  RbpfSlam slam(RbpfParams{}, 1);
  slam.initialize(w.robot.start);
  sim::Simulator sim(w, 1);
  for (int k = 0; k < 40; ++k) {
    slam.update(sim.scan(), sim.odometry());
    sim.step({0.1, 0.5});
  }
  sim::WorldSpec moved = w;
  moved.robot.start = {4.8, 1.2, 2.0};
  sim::Simulator sim2(moved, 2);
  for (int k = 0; k < 60; ++k) {
    const PoseEstimate e = slam.update(sim2.scan(), sim2.odometry());
    ASSERT_TRUE(std::isfinite(e.X_MR.x) && std::isfinite(e.X_MR.y));
    // Wherever it believes it is, it stays within reach of the room.
    ASSERT_LT(std::hypot(e.X_MR.x - 3.0, e.X_MR.y - 3.0), 10.0) << "step " << k;
    sim2.step({0.1, 0.5});
  }
  EXPECT_GE(slam.stats().odometry_jumps, 1u);
  const auto m = slam.map();
  ASSERT_TRUE(m.has_value());
  // The grid starts at 10 x 10 m around the start; it may grow, not run away.
  EXPECT_LE(m->width * m->resolution_m, 30.0);
  EXPECT_LE(m->height * m->resolution_m, 30.0);
}

}  // namespace
}  // namespace activeslam::slam
