#include "activeslam/app/training_env.hpp"

#include <gtest/gtest.h>

namespace activeslam::app {
namespace {

// Straight at the goal of an empty room: the goal reward ends the episode there, the paper
// reward (no goal in its task) runs on to max_steps or a collision.
sim::WorldSpec empty_room() {
  sim::WorldSpec w;
  w.room.width_m = 6.0;
  w.room.height_m = 3.0;
  w.robot.start = {1.0, 1.5, 0.0};
  w.goal.position = {2.0, 1.5};
  w.max_steps = 60;
  return w;
}

TEST(TrainingEnv, GoalsEndOnlyGoalRewardEpisodes) {
  for (auto kind : {policy::RewardKind::kGoal, policy::RewardKind::kPaper}) {
    TrainingEnvParams p;
    p.reward = kind;
    p.observation.with_goal = kind == policy::RewardKind::kGoal;
    TrainingEnv env(p, empty_room());
    env.reset(1);
    EnvStep s;
    int steps = 0;
    do {
      s = env.step(7);  // 0.2 m/s straight ahead
      ++steps;
    } while (!s.terminated && !s.truncated);
    if (kind == policy::RewardKind::kGoal) {
      EXPECT_EQ(s.outcome, "goal");
      EXPECT_TRUE(s.terminated);
      EXPECT_LT(steps, 30);
    } else {
      // 60 steps at 0.04 m: 2.4 m, past the goal and short of the far wall.
      EXPECT_EQ(s.outcome, "timeout");
      EXPECT_TRUE(s.truncated);
      EXPECT_FALSE(s.terminated);
      EXPECT_EQ(steps, 60);
    }
  }
}

TEST(TrainingEnv, ClearancePenaltyNearAWall) {
  TrainingEnvParams p;
  sim::WorldSpec w = empty_room();
  w.robot.start = {1.0, 0.35, 0.0};  // the robot's surface under 0.2 m from the wall
  w.goal.position = {5.0, 0.35};
  TrainingEnv env(p, w);
  env.reset(1);
  const double near = env.step(7).reward;
  p.reward_params.clearance_weight = 0.0;
  TrainingEnv env2(p, w);
  env2.reset(1);
  const double off = env2.step(7).reward;
  EXPECT_LT(near, off - 0.5);
}

}  // namespace
}  // namespace activeslam::app
