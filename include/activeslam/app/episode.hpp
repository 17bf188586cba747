#pragma once
// One simulated episode driven by the goal seeker, with what it measured. Shared by
// activeslam_run and the tests so that both exercise the same loop.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sim/simulator.hpp"

namespace activeslam::app {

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
  std::uint64_t trajectory_hash = 0; ///< FNV-1a over poses, odometry and scans of every step
};

/// Called after every step (for progress lines); may be empty.
using StepObserver = std::function<void(const sim::Simulator&, const EpisodeRecord&)>;

EpisodeRecord run_goal_seeker_episode(const sim::WorldSpec& world, std::uint64_t seed,
                                      const StepObserver& observer = {});

/// FNV-1a 64-bit, folded over raw bytes.
std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 14695981039346656037ULL);

}  // namespace activeslam::app
