// Differential-drive kinematics, limits, collisions, people and determinism of the simulator.
#include <gtest/gtest.h>

#include <cmath>

#include "activeslam/common/hash.hpp"
#include "activeslam/sim/simulator.hpp"
#include "activeslam/sim/world_io.hpp"
#include "test_worlds.hpp"

namespace activeslam::sim {
namespace {

using testing::box;
using testing::cylinder;
using testing::open_room;
using testing::person;

constexpr double kTol = 2e-4;  // Box2D works in float

TEST(Drive, ArcMatchesClosedFormDifferentialDrive) {
  WorldSpec w = open_room();
  const Pose2 s{8.0, 9.0, 0.3};
  w.robot.start = s;
  Simulator sim(w, 1);
  const double v = 0.4, om = kPi / 6;
  for (int k = 1; k <= 15; ++k) {
    sim.step({v, om});
    const double t = k * w.dt_s;
    const double x = s.x + v / om * (std::sin(s.yaw + om * t) - std::sin(s.yaw));
    const double y = s.y - v / om * (std::cos(s.yaw + om * t) - std::cos(s.yaw));
    const Pose2& p = sim.ground_truth().X_WR;
    ASSERT_NEAR(p.x, x, kTol) << "step " << k;
    ASSERT_NEAR(p.y, y, kTol) << "step " << k;
    ASSERT_NEAR(wrap_angle(p.yaw - (s.yaw + om * t)), 0.0, kTol) << "step " << k;
  }
}

TEST(Drive, StraightLineAndTurnInPlace) {
  WorldSpec w = open_room();
  w.robot.start = {9.0, 9.0, -0.5};
  Simulator sim(w, 1);
  for (int k = 0; k < 10; ++k) sim.step({0.2, 0.0});
  const Pose2 p = sim.ground_truth().X_WR;
  EXPECT_NEAR(p.x, 9.0 + 0.4 * std::cos(-0.5), kTol);
  EXPECT_NEAR(p.y, 9.0 + 0.4 * std::sin(-0.5), kTol);
  for (int k = 0; k < 5; ++k) sim.step({0.0, -1.0});
  const Pose2 q = sim.ground_truth().X_WR;
  EXPECT_NEAR(q.x, p.x, kTol);
  EXPECT_NEAR(q.y, p.y, kTol);
  EXPECT_NEAR(wrap_angle(q.yaw - (-0.5 - 1.0)), 0.0, kTol);
}

TEST(Drive, CommandsAreClampedToTheKobukiLimits) {
  WorldSpec w = open_room();
  Simulator sim(w, 1);
  sim.step({5.0, 10.0});
  EXPECT_DOUBLE_EQ(sim.ground_truth().v_mps, 0.7);
  EXPECT_DOUBLE_EQ(sim.ground_truth().omega_radps, 3.14);
}

TEST(Drive, AccelerationLimitRampsTheSpeed) {
  WorldSpec w = open_room();
  w.robot.max_accel_mps2 = 0.5;
  w.substeps = 4;
  Simulator sim(w, 1);
  sim.step({0.4, 0.0});
  // Four physics steps of 0.05 s at 0.025, 0.05, 0.075, 0.1 m/s.
  EXPECT_NEAR(sim.ground_truth().v_mps, 0.1, 1e-12);
  EXPECT_NEAR(sim.ground_truth().X_WR.x - 10.0, 0.05 * (0.025 + 0.05 + 0.075 + 0.1), kTol);
  for (int k = 0; k < 5; ++k) sim.step({0.4, 0.0});
  EXPECT_NEAR(sim.ground_truth().v_mps, 0.4, 1e-12);
}

TEST(Drive, NonFiniteCommandIsRejected) {
  Simulator sim(open_room(), 1);
  EXPECT_THROW(sim.step({std::nan(""), 0.0}), std::invalid_argument);
  EXPECT_THROW(sim.step({0.1, std::numeric_limits<double>::infinity()}), std::invalid_argument);
}

// Drives straight at an obstacle whose surface is `gap` ahead: the collision must be flagged
// in the step during which the gap (less the contact margin) is covered, and not before.
void expect_collision_at_exact_step(const ObstacleSpec& obstacle, double gap_m,
                                    const std::string& label) {
  WorldSpec w = open_room();
  w.obstacles.push_back(obstacle);
  Simulator sim(w, 1);
  const double per_step = 0.4 * w.dt_s;
  const int expected = static_cast<int>(std::ceil((gap_m - kContactMargin_m) / per_step));
  for (int k = 1; k < expected; ++k) {
    ASSERT_EQ(sim.step({0.4, 0.0}).outcome, Outcome::kRunning) << "early collision at " << k;
  }
  const StepResult& r = sim.step({0.4, 0.0});
  EXPECT_EQ(r.outcome, Outcome::kCollision);
  EXPECT_EQ(r.step, expected);
  EXPECT_EQ(r.collided_with, label);
  EXPECT_THROW(sim.step({0.4, 0.0}), std::logic_error);
}

TEST(Collision, CylinderAtTheExactStep) {
  // Surface gap 12 - 0.3 - 10 - 0.177 = 1.523 m; (1.523 - 0.01) / 0.08 = 18.9 -> step 19.
  expect_collision_at_exact_step(cylinder(12.0, 10.0, 0.3), 1.523, "obstacles[0] (cylinder)");
}

TEST(Collision, BoxAtTheExactStep) {
  // Face at 11.9: gap 1.9 - 0.177 = 1.723 m -> step 22.
  expect_collision_at_exact_step(box(12.4, 10.0, 1.0, 2.0, 0.0), 1.723, "obstacles[0] (box)");
}

TEST(Collision, RoomWall) {
  WorldSpec w = open_room();
  w.robot.start = {19.0, 10.0, 0.0};
  Simulator sim(w, 1);
  // Gap 1 - 0.177 = 0.823 m -> (0.813 / 0.08) = 10.2 -> step 11.
  for (int k = 1; k <= 10; ++k) ASSERT_EQ(sim.step({0.4, 0.0}).outcome, Outcome::kRunning);
  EXPECT_EQ(sim.step({0.4, 0.0}).collided_with, "room wall");
}

TEST(Collision, WalkingPersonHitsAStandingRobot) {
  WorldSpec w = open_room();
  w.obstacles.push_back(person({{10.0, 13.0}, {10.0, 5.0}}, 1.0, PathMode::kPingPong));
  Simulator sim(w, 1);
  // The person's surface starts 3 - 0.25 - 0.177 = 2.573 m away, closing at 1 m/s.
  int steps = 0;
  while (!sim.last_result().done()) {
    sim.step({0.0, 0.0});
    ++steps;
  }
  EXPECT_EQ(sim.last_result().outcome, Outcome::kCollision);
  EXPECT_EQ(sim.last_result().collided_with, "obstacles[0] (person)");
  EXPECT_EQ(steps, static_cast<int>(std::ceil((2.573 - kContactMargin_m) / 0.2)));
}

TEST(Episode, GoalAndTimeoutEndTheEpisode) {
  WorldSpec w = open_room();
  w.goal = {{11.0, 10.0}, 0.3};
  Simulator sim(w, 1);
  // 0.7 m at 0.4 m/s * 0.2 s per step: within tolerance after 9 steps (0.72 m).
  int k = 0;
  while (!sim.last_result().done()) {
    sim.step({0.4, 0.0});
    ++k;
  }
  EXPECT_EQ(sim.last_result().outcome, Outcome::kGoal);
  EXPECT_EQ(k, 9);

  w.max_steps = 7;
  Simulator sim2(w, 1);
  for (int i = 0; i < 7; ++i) sim2.step({0.0, 0.5});
  EXPECT_EQ(sim2.last_result().outcome, Outcome::kTimeout);
  EXPECT_EQ(sim2.last_result().step, 7);
}

TEST(People, PingPongAndLoopFollowTheirPaths) {
  const auto pp = person({{2, 2}, {6, 2}}, 0.8, PathMode::kPingPong);
  EXPECT_NEAR(person_position_at(pp, 2.0).x, 3.6, 1e-12);
  EXPECT_NEAR(person_position_at(pp, 6.0).x, 5.2, 1e-12);   // 4.8 m: turned back at 4 m
  EXPECT_NEAR(person_position_at(pp, 10.0).x, 2.0, 1e-12);  // 8 m: back at the start
  const auto loop = person({{2, 2}, {6, 2}, {6, 5}}, 1.0, PathMode::kLoop, 1.0);
  // Perimeter 4 + 3 + 5 = 12; at t = 5 s it is 6 m along: 2 m up the second edge.
  const Vec2 p = person_position_at(loop, 5.0);
  EXPECT_NEAR(p.x, 6.0, 1e-12);
  EXPECT_NEAR(p.y, 4.0, 1e-12);
  // 12.0 m along: back at the first point, then continuing.
  EXPECT_NEAR(person_position_at(loop, 11.0).x, 2.0, 1e-12);
}

TEST(People, SimulatedPersonWalksItsPathStepByStep) {
  WorldSpec w = open_room();
  w.obstacles.push_back(person({{3, 3}, {7, 3}, {7, 6}}, 0.8, PathMode::kPingPong, 0.5));
  Simulator sim(w, 1);
  for (int k = 1; k <= 60; ++k) {
    sim.step({0.0, 0.0});
    const Vec2 expected = person_position_at(w.obstacles[0], k * w.dt_s);
    const Pose2& got = sim.ground_truth().obstacles[0].X_WO;
    ASSERT_NEAR(got.x, expected.x, 1e-3) << "step " << k;
    ASSERT_NEAR(got.y, expected.y, 1e-3) << "step " << k;
  }
}

TEST(GroundTruth, ReportsEveryObstacleAndTheClearance) {
  WorldSpec w = open_room();
  w.obstacles.push_back(cylinder(12.0, 10.0, 0.3));
  w.obstacles.push_back(box(10.0, 7.0, 1.0, 1.0, 0.0));
  Simulator sim(w, 1);
  ASSERT_EQ(sim.ground_truth().obstacles.size(), 2u);
  EXPECT_EQ(sim.ground_truth().obstacles[1].type, ObstacleType::kBox);
  EXPECT_NEAR(sim.ground_truth().obstacles[0].X_WO.x, 12.0, 1e-9);
  // Nearest: the cylinder, 2 - 0.3 - 0.177 m away (the box is 2.5 - 0.177).
  EXPECT_NEAR(sim.clearance_m(), 1.523, kTol);
}

std::uint64_t hash_of_scripted_run(const WorldSpec& w, std::uint64_t seed) {
  Simulator sim(w, seed);
  std::uint64_t h = fnv1a(nullptr, 0);
  for (int k = 0; k < 120 && !sim.last_result().done(); ++k) {
    sim.step({0.3, 0.4 * std::sin(0.1 * k)});
    const auto& gt = sim.ground_truth().X_WR;
    const auto& od = sim.odometry().X_OR;
    const double v[6] = {gt.x, gt.y, gt.yaw, od.x, od.y, od.yaw};
    h = fnv1a(v, sizeof v, h);
    h = fnv1a(sim.scan().ranges_m.data(), sim.scan().ranges_m.size() * 4, h);
  }
  return h;
}

TEST(Determinism, SameSeedGivesABitIdenticalRun) {
  const WorldSpec w = load_world_file(ACTIVESLAM_WORLDS_DIR "/dynamic.yaml");
  const auto a = hash_of_scripted_run(w, 42);
  EXPECT_EQ(a, hash_of_scripted_run(w, 42));
  EXPECT_NE(a, hash_of_scripted_run(w, 43));
  // reset() with the same seed replays the episode as a new simulator does.
  Simulator sim(w, 7);
  for (int k = 0; k < 20; ++k) sim.step({0.2, 0.1});
  const auto scan_a = sim.scan().ranges_m;
  sim.reset(7);
  for (int k = 0; k < 20; ++k) sim.step({0.2, 0.1});
  EXPECT_EQ(scan_a, sim.scan().ranges_m);
}

}  // namespace
}  // namespace activeslam::sim
