#pragma once
// One simulated episode and what it measured. Two ways to run it: calling the components
// directly (run_direct_episode), and through the LCM bus in lock-step (run_lockstep_episode,
// what activeslam_run does). Both must give the same trajectory.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "activeslam/node/nav_node.hpp"
#include "activeslam/common/pose2.hpp"
#include "activeslam/sim/simulator.hpp"

namespace activeslam::node {

struct EpisodeRecord {
  std::string world;
  std::uint64_t seed = 0;
  sim::Outcome outcome = sim::Outcome::kRunning;
  std::string collided_with;
  int steps = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double path_length_m = 0.0;
  double min_clearance_m = 0.0;
  double final_goal_distance_m = 0.0;
  double odom_final_error_m = 0.0;  ///< dead-reckoned vs true final position
  std::vector<std::int64_t> utime;
  std::vector<Pose2> X_WR_true;
  std::vector<Pose2> X_WR_odom;      ///< odometry, expressed in the world via the start pose
  std::vector<std::int64_t> est_utime;
  std::vector<Pose2> X_WR_est;       ///< the estimator's online estimate at each control step
  std::vector<Pose2> X_WR_slam;      ///< the most likely particle's path (rbpf), same steps
  std::string estimator;
  double ate_rmse_m = 0.0;           ///< X_WR_slam (or X_WR_est) vs truth, at the same utimes
  double ate_online_rmse_m = 0.0;    ///< X_WR_est vs truth
  double odom_ate_rmse_m = 0.0;      ///< odometry alone vs truth
  double slam_update_ms_median = 0.0;
  std::uint64_t slam_divergences = 0;      ///< RbpfSlam::Stats::divergences
  std::uint64_t slam_gated_particles = 0;  ///< RbpfSlam::Stats::gated_particles
  std::optional<slam::OccupancyGrid> map;
  std::uint64_t trajectory_hash = 0; ///< FNV-1a over poses, odometry and scans of every step
  std::string mode;                  ///< the planner's mode(s) over the run, e.g. "d3qn"
  std::vector<int> actions;          ///< per step: the discrete action, -1 for continuous
  std::vector<sim::VelocityCommand> commands;  ///< per step: what the simulator was driven with
  std::vector<std::string> modes;    ///< per step: what decided
  double policy_forward_us_median = 0.0;  ///< 0 without a network
  double final_pose_error_m = 0.0;   ///< the last online estimate vs the truth at its time
  /// Explore mode: the explorer found no reachable frontier left (and was home, if asked).
  bool explored = false;
  /// Explore mode: each MAP against the truth (report::reachable_free_area).
  struct CoverageSample {
    double t_s = 0.0;
    double coverage = 0.0;    ///< of the reachable free area
    double explored_m2 = 0.0;
    double precision = 0.0;   ///< report::evaluate_map's, on that map
  };
  std::vector<CoverageSample> coverage;
  double reachable_area_m2 = 0.0;
  int explore_choices = 0;        ///< viewpoints chosen
  int explore_loop_closures = 0;  ///< of them, returns to visited places
};

/// Explore mode's figures of a run (metrics.json, activeslam_eval). Times and path lengths
/// to a coverage are negative when it was not reached.
struct ExploreSummary {
  double coverage = 0.0;      ///< of the reachable free area, by the last map
  double explored_m2 = 0.0;
  double reachable_m2 = 0.0;
  double time_to_90_coverage_s = -1.0;
  double time_to_95_coverage_s = -1.0;
  double path_to_95_coverage_m = -1.0;  ///< the true path driven to reach 95%
};
ExploreSummary summarize_exploration(const EpisodeRecord& rec);

/// Called after every step (for progress lines); may be empty.
using StepObserver = std::function<void(const sim::Simulator&, const EpisodeRecord&)>;

/// The navigation settings for a world: `chosen` (planner, estimator, sensor, models, SLAM
/// settings, seed) with what the world fixes put in: the lidar mount, the robot's size, the
/// odometry noise model and the SLAM insertion range (the lidar's).
NavParams nav_params_for(const sim::WorldSpec& world, NavParams chosen = {});

/// Simulator, estimator and goal seeker called directly: the reference for the bus.
EpisodeRecord run_direct_episode(const sim::WorldSpec& world, std::uint64_t seed,
                                 slam::EstimatorKind estimator = slam::EstimatorKind::kRbpf,
                                 const StepObserver& observer = {},
                                 nav::PlannerMode mode = nav::PlannerMode::kGoalSeeker);

struct LockstepOptions {
  std::optional<NavParams> nav;  ///< default: nav_params_for(world), seeded with the run's seed
  std::string log_path;   ///< record all traffic to this LCM log ("" = none)
  std::string mirror_url; ///< also publish all traffic here, e.g. for lcm-spy ("" = none)
  StepObserver observer;
  bool realtime = false;  ///< pace the steps at wall-clock speed (dt_s each) instead of flat out
  /// Called once with the run's bus after the components are on it (e.g. a live view).
  std::function<void(bus::Bus&)> on_bus;
  /// Camera mode (nav.planner.sensor camera): after each step's decision, the frame the
  /// planner saw (RGB and true depth) and the depth it predicted from it.
  std::function<void(int step, const sensors::CameraFrame& frame, const std::vector<float>& predicted)>
      on_camera;
  /// Explore mode, evaluation: also end once a map covers this fraction of the reachable free
  /// area (read from the truth; 0: only when the explorer is done or the steps run out).
  double stop_at_coverage = 0.0;
};

/// SimNode and NavNode on one in-process (memq://) bus, stepped in lock-step.
EpisodeRecord run_lockstep_episode(const sim::WorldSpec& world, std::uint64_t seed,
                                   const LockstepOptions& options = {});

}  // namespace activeslam::node
