// The stand-in planner end to end on the paper's worlds.
#include <gtest/gtest.h>

#include "activeslam/node/episode.hpp"
#include "activeslam/sim/world_io.hpp"

namespace activeslam::node {
namespace {

TEST(Episode, GoalSeekerReachesEveryPaperGoalWithPerfectOdometry) {
  for (const char* name : {"two_static", "four_static", "dynamic"}) {
    sim::WorldSpec w = sim::load_world_file(sim::resolve_world_path(name));
    w.odometry.alpha = {0, 0, 0, 0};
    const EpisodeRecord r = run_direct_episode(w, 1);
    EXPECT_EQ(r.outcome, sim::Outcome::kGoal) << name << " ended in " << sim::to_string(r.outcome)
                                              << " " << r.collided_with;
    EXPECT_GT(r.min_clearance_m, 0.05) << name;
    // Avoiding the obstacles costs a detour, but not a wander.
    const double straight = distance({w.robot.start.x, w.robot.start.y}, w.goal.position);
    EXPECT_GT(r.path_length_m, straight - w.goal.tolerance_m) << name;
    EXPECT_LT(r.path_length_m, 2.0 * straight) << name;
    EXPECT_NEAR(r.odom_final_error_m, 0.0, 1e-3) << name;
  }
}

TEST(Episode, NoisyOdometryDriftsAndRecordsEveryStep) {
  const sim::WorldSpec w = sim::load_world_file(sim::resolve_world_path("four_static"));
  const EpisodeRecord r = run_direct_episode(w, 2);
  EXPECT_EQ(r.X_WR_true.size(), static_cast<size_t>(r.steps) + 1);
  EXPECT_EQ(r.utime.back(), static_cast<std::int64_t>(r.steps) * 200000);
  EXPECT_GT(r.odom_final_error_m, 0.0);
}

TEST(Episode, FullEpisodeHashRepeats) {
  const sim::WorldSpec w = sim::load_world_file(sim::resolve_world_path("four_static"));
  const auto a = run_direct_episode(w, 5);
  const auto b = run_direct_episode(w, 5);
  EXPECT_EQ(a.trajectory_hash, b.trajectory_hash);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_NE(a.trajectory_hash, run_direct_episode(w, 6).trajectory_hash);
}

TEST(Episode, LockstepOverTheBusGivesTheDirectTrajectory) {
  for (const char* name : {"two_static", "four_static", "dynamic"})
    for (std::uint64_t seed : {1u, 2u}) {
      const sim::WorldSpec w = sim::load_world_file(sim::resolve_world_path(name));
      const EpisodeRecord direct = run_direct_episode(w, seed);
      const EpisodeRecord bus = run_lockstep_episode(w, seed);
      EXPECT_EQ(bus.trajectory_hash, direct.trajectory_hash) << name << " seed " << seed;
      EXPECT_EQ(bus.steps, direct.steps) << name;
      EXPECT_EQ(bus.outcome, direct.outcome) << name;
      ASSERT_EQ(bus.X_WR_true.size(), direct.X_WR_true.size());
      EXPECT_EQ(bus.X_WR_true.back().x, direct.X_WR_true.back().x);
    }
}

}  // namespace
}  // namespace activeslam::node
