// The filter's bounds and what it takes from the data: the range noise measured from the
// scans, the motion gate, the grid's size limit and divergence detection.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/worlds.hpp"
#include "activeslam/sim/simulator.hpp"
#include "activeslam/sim/world_io.hpp"
#include "activeslam/slam/rbpf_slam.hpp"
#include "activeslam/slam/scan_noise.hpp"

namespace activeslam::slam {
namespace {

sim::WorldSpec world(const char* name) {
  return sim::load_world_file(sim::resolve_world_path(name));
}

TEST(ScanNoise, MeasuresTheRangeNoiseOfASimulatedLidar) {
  for (double sigma : {0.03, 0.1, 0.3}) {
    sim::WorldSpec w = world("four_static");
    w.lidar.noise_std_m = sigma;
    sim::Simulator sim(w, 3);
    const double est = estimate_range_noise_std_m(sim.scan());
    EXPECT_NEAR(est, sigma, 0.25 * sigma) << sigma;
  }
  // A quiet lidar reads as quiet: below what the filter's defaults assume.
  sim::Simulator quiet(world("four_static"), 3);
  EXPECT_LT(estimate_range_noise_std_m(quiet.scan()), 0.03);
}

TEST(ScanNoise, TooFewNeighbouringReturnsMeasureNothing) {
  sensors::LaserScan s;
  s.angle_increment_rad = 0.01;
  s.range_min_m = 0.1;
  s.range_max_m = 10.0;
  s.ranges_m.assign(100, std::numeric_limits<float>::infinity());
  for (int i = 0; i < 100; i += 2) s.ranges_m[static_cast<size_t>(i)] = 2.0f;  // no runs of 3
  EXPECT_TRUE(std::isnan(estimate_range_noise_std_m(s)));
}

// Runs `steps` control steps, the robot circling on a 0.1 m radius where it stands.
void drive(RbpfSlam& slam, sim::Simulator& sim, int steps) {
  for (int k = 0; k < steps; ++k) {
    slam.update(sim.scan(), sim.odometry());
    sim.step({0.05, 0.5});
  }
}

TEST(RbpfSlam, TheLikelihoodAndScanMatchingWidenForANoisyLidarOnly) {
  const RbpfParams d;
  for (double sigma : {0.01, 0.2}) {
    sim::WorldSpec w = world("four_static");
    w.lidar.noise_std_m = sigma;
    for (bool derive : {true, false}) {
      RbpfParams p;
      p.noise_from_scans = derive;
      RbpfSlam slam(p, 1);
      slam.initialize(w.robot.start);
      sim::Simulator sim(w, 1);
      drive(slam, sim, 15);
      const RbpfParams& e = slam.effective_params();
      if (derive && sigma > d.lf_std_hit_m) {
        EXPECT_NEAR(slam.stats().range_noise_std_m, sigma, 0.25 * sigma);
        EXPECT_NEAR(e.lf_std_hit_m, sigma, 0.25 * sigma);
        EXPECT_NEAR(e.lf_max_corr_m, 4 * sigma, sigma);
        EXPECT_NEAR(e.icp_smallest_threshold_dist_m, 2 * sigma, 0.5 * sigma);
      } else {
        EXPECT_DOUBLE_EQ(e.lf_std_hit_m, d.lf_std_hit_m) << sigma << derive;
        EXPECT_DOUBLE_EQ(e.lf_max_corr_m, d.lf_max_corr_m) << sigma << derive;
        EXPECT_DOUBLE_EQ(e.icp_smallest_threshold_dist_m, d.icp_smallest_threshold_dist_m);
      }
    }
  }
}

// The robot is carried 0.9 m ahead while its odometry restarts (a jump, ignored): the
// scans now match the map 0.9 m from where the odometry says the robot is. A scan matcher
// with a window that wide follows them; the gate must not let any particle do so.
struct Jump {
  double worst_from_prediction_m = 0.0;  // over the particles, after the carry
  std::uint64_t gated = 0;
};
Jump carried(double gate_sigmas) {
  sim::WorldSpec w = world("four_static");
  w.robot.start = {0.8, 0.8, 0.0};  // along y = 0.8, clear of every obstacle
  RbpfParams p;
  p.icp_threshold_dist_m = 1.2;
  p.gate_sigmas = gate_sigmas;
  RbpfSlam slam(p, 1);
  slam.initialize(w.robot.start);
  sim::Simulator sim(w, 1);
  for (int k = 0; k < 20; ++k) {
    slam.update(sim.scan(), sim.odometry());
    sim.step({0.3, 0.0});
  }
  std::vector<Pose2> before = slam.particle_poses();
  double mean_x = 0, mean_y = 0;
  for (const auto& q : before) mean_x += q.x / before.size(), mean_y += q.y / before.size();
  sim::WorldSpec moved = w;
  const Pose2 t = sim.ground_truth().X_WR;
  moved.robot.start = {t.x + 0.9 * std::cos(t.yaw), t.y + 0.9 * std::sin(t.yaw), t.yaw};
  sim::Simulator sim2(moved, 2);
  Jump j;
  Pose2 odom_since{};  // what the odometry says the robot did after the carry
  std::optional<Pose2> last;
  for (int k = 0; k < 12; ++k) {
    const auto o = sim2.odometry();
    if (last) odom_since = odom_since * (last->inverse() * o.X_OR);
    last = o.X_OR;
    slam.update(sim2.scan(), o);
    for (const auto& q : slam.particle_poses())
      j.worst_from_prediction_m =
          std::max(j.worst_from_prediction_m,
                   std::hypot(q.x - (mean_x + std::cos(t.yaw) * odom_since.x),
                              q.y - (mean_y + std::sin(t.yaw) * odom_since.x)));
    sim2.step({0.3, 0.0});
  }
  j.gated = slam.stats().gated_particles;
  EXPECT_GE(slam.stats().odometry_jumps, 1u);
  return j;
}

TEST(RbpfSlam, TheMotionGateHoldsBackAParticleThatJumpsWithTheScans) {
  const Jump ungated = carried(0.0);
  const Jump gated = carried(RbpfParams{}.gate_sigmas);
  EXPECT_GT(ungated.worst_from_prediction_m, 0.75);  // the scan matcher does follow the scans
  EXPECT_EQ(ungated.gated, 0u);
  EXPECT_GT(gated.gated, 0u);
  // Held within the gate: its minimum (0.5 m) plus 5 sigma of the motion over the steps.
  EXPECT_LT(gated.worst_from_prediction_m, 0.7);
}

// The robot is carried out of the room into a 12 x 2 m corridor, and its odometry restarts
// (a jump, ignored): its scans fit the room's map nowhere.
TEST(RbpfSlam, ScansThatStopFittingTheMapAreADivergence) {
  const sim::WorldSpec w = world("four_static");
  RbpfSlam slam(RbpfParams{}, 1);
  slam.initialize(w.robot.start);
  sim::Simulator sim(w, 1);
  drive(slam, sim, 60);
  EXPECT_EQ(slam.stats().divergences, 0u);
  EXPECT_FALSE(slam.stats().diverged);
  ASSERT_FALSE(slam.stats().scan_fit.empty());
  for (double f : slam.stats().scan_fit) {
    if (std::isfinite(f)) {
      EXPECT_GT(f, RbpfParams{}.divergence_fit);
    }
  }
  const sim::WorldSpec corridor = test::corridor_like(w);
  sim::Simulator sim2(corridor, 2);
  drive(slam, sim2, 80);
  EXPECT_GE(slam.stats().divergences, 1u);
  EXPECT_GT(slam.stats().first_divergence_utime, 0);
  EXPECT_TRUE(slam.stats().diverged);
  EXPECT_GT(slam.stats().unfit_scans, 0u);  // the room's map was not painted over
}

// The particles' largest spread about their mean over the updates, across a corridor and along
// it (standard deviations, m).
struct Spread {
  double across_m = 0.0, along_m = 0.0;
};
// A robot drives 3 m straight down the middle of a 40 x 1.5 m corridor whose ends the 12 m
// lidar never sees: the walls fix each particle across the corridor and say nothing along it.
Spread corridor_spread(Proposal proposal) {
  sim::WorldSpec w = world("four_static");
  w.room = {40.0, 1.5, 0.1};
  w.obstacles.clear();
  w.robot.start = {20.0, 0.75, 0.0};
  w.goal.position = {30.0, 0.75};
  RbpfParams p;
  p.proposal = proposal;
  RbpfSlam slam(p, 1);
  slam.initialize(w.robot.start);
  sim::Simulator sim(w, 1);
  Spread worst;
  for (int k = 0; k < 15; ++k) {
    slam.update(sim.scan(), sim.odometry());
    sim.step({0.5, 0.0});
    const auto poses = slam.particle_poses();
    double mx = 0, my = 0;
    for (const auto& q : poses) mx += q.x / poses.size(), my += q.y / poses.size();
    double sx = 0, sy = 0;
    for (const auto& q : poses) sx += (q.x - mx) * (q.x - mx) / poses.size(), sy += (q.y - my) * (q.y - my) / poses.size();
    worst.across_m = std::max(worst.across_m, std::sqrt(sy));
    worst.along_m = std::max(worst.along_m, std::sqrt(sx));
  }
  return worst;
}

// The filter draws its particles from the scan's Gaussian times the odometry's: held to the
// walls across the corridor, spread by the motion model along it; MRPT's proposal scatters them
// by ICP's covariance every way.
TEST(RbpfSlam, ParticlesAreDrawnFromTheScanAcrossACorridorAndTheOdometryAlongIt) {
  const Spread scan = corridor_spread(Proposal::kScan);
  const Spread icp = corridor_spread(Proposal::kIcp);
  // Measured: scan 5 mm across, 46 mm along; ICP's 12 and 20 mm.
  EXPECT_GT(scan.along_m, 4 * scan.across_m) << scan.along_m << " " << scan.across_m;
  EXPECT_LT(icp.along_m, 2.5 * icp.across_m) << icp.along_m << " " << icp.across_m;
  EXPECT_LT(scan.across_m, 0.6 * icp.across_m) << scan.across_m << " " << icp.across_m;
}

TEST(RbpfSlam, AGridCoversItsRoomAndNeverGrowsPastItsLimit) {
  sim::WorldSpec w = world("four_static");
  for (double limit : {400.0, 4.0}) {
    RbpfParams p;
    p.max_map_side_m = limit;
    p.max_insert_distance_m = w.lidar.range_max_m;
    RbpfSlam slam(p, 1);
    slam.initialize(w.robot.start);
    sim::Simulator sim(w, 1);
    drive(slam, sim, 30);
    const auto m = slam.map();
    ASSERT_TRUE(m.has_value());
    const double res = m->resolution_m;
    if (limit < 100) {  // the room is 6 m: every scan would grow the grid past the limit
      EXPECT_GT(slam.stats().grid_limit_skips, 0u);
      EXPECT_LE(m->width * res, limit + 1e-6);
      EXPECT_LE(m->height * res, limit + 1e-6);
    } else {
      // The 12 m lidar sees the whole room: the grid covers it, out to the walls' outer faces
      // (the rays end on their inner faces) and a cell's slack, and no more.
      EXPECT_EQ(slam.stats().grid_limit_skips, 0u);
      const double t = w.room.wall_thickness_m, slack = 2 * res;
      EXPECT_GE(m->origin_x_m, -t - slack);
      EXPECT_GE(m->origin_y_m, -t - slack);
      EXPECT_LE(m->origin_x_m + m->width * res, w.room.width_m + t + slack);
      EXPECT_LE(m->origin_y_m + m->height * res, w.room.height_m + t + slack);
      EXPECT_GT(m->width * res, w.room.width_m - 2 * t);
      EXPECT_GT(m->height * res, w.room.height_m - 2 * t);
    }
  }
}

}  // namespace
}  // namespace activeslam::slam
