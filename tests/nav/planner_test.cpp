// The hybrid planner against a person who walks across its way, in the simulator: without
// the rollout check the path leads into the person; with it the robot lets the person pass.
#include "activeslam/nav/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "../sim/test_worlds.hpp"
#include "activeslam/common/config_error.hpp"
#include "activeslam/sim/simulator.hpp"

namespace activeslam::nav {
namespace {

// The robot heads for a goal 6 m ahead; a person walking at the paper's 0.6 m/s crosses
// the straight line to it 2.5 m out, just when the robot would get there.
sim::WorldSpec crossing() {
  sim::WorldSpec w = sim::testing::open_room();
  w.lidar.noise_std_m = 0.01;
  w.goal.position = {16.0, 10.0};
  w.obstacles = {sim::testing::person({{12.5, 6.2}, {12.5, 16.0}}, 0.6, sim::PathMode::kPingPong)};
  return w;
}

// One episode of `w` driven by `planner` on the true pose and with no map (what is under test
// is the planner, not SLAM); `on_command` sees every command.
template <class OnCommand>
sim::StepResult drive_on_truth(const sim::WorldSpec& w, std::uint64_t seed, Planner& planner, OnCommand on_command) {
  sim::Simulator sim(w, seed);
  while (!sim.last_result().done()) {
    const Decision d = planner.decide({sim.scan(), w.lidar.X_RL, sim.ground_truth().X_WR, w.goal.position});
    on_command(d.twist);
    sim.step({d.twist.v_mps, d.twist.omega_radps});
  }
  return sim.last_result();
}

sim::Outcome drive(const HybridParams& p, std::string* collided_with) {
  HybridPlanner planner(kHybridDefaultModel, p);
  const sim::StepResult r = drive_on_truth(crossing(), 3, planner, [](const Twist&) {});
  *collided_with = r.collided_with;
  return r.outcome;
}

TEST(HybridPlanner, RolloutCheckLetsACrossingPersonPass) {
  HybridParams unchecked;
  unchecked.check_horizon_s = 0;
  std::string hit;
  ASSERT_EQ(drive(unchecked, &hit), sim::Outcome::kCollision) << "the fixture is no conflict";
  EXPECT_EQ(hit, "obstacles[0] (person)");
  EXPECT_EQ(drive(HybridParams{}, &hit), sim::Outcome::kGoal) << hit;
}

TEST(HybridPlanner, RefusesBadParams) {
  HybridParams p;
  p.safety_margin_m = -0.1;
  EXPECT_THROW(HybridPlanner(kHybridDefaultModel, p), std::invalid_argument);
  p = {};
  p.clear_distance_m = p.avoid_distance_m / 2;
  EXPECT_THROW(HybridPlanner(kHybridDefaultModel, p), std::invalid_argument);
}

// A wall across the open room with a gap of 0.56 m (the robot's diameter + 0.2 m), and the
// robot just before it, 0.1 m off the gap's centre and facing it: no forward arc clears both
// jambs by radius + safety, and turning in place faces the goal best.
sim::Outcome drive_at_gap(const ClassicalParams& p, int* backup_steps) {
  sim::WorldSpec w = sim::testing::open_room();
  w.walls = {{{12.0, 0.0}, {12.0, 9.8}, 0.1}, {{12.0, 10.36}, {12.0, 20.0}, 0.1}};
  w.robot.start = {11.75, 9.98, 0.14};
  w.goal.position = {14.0, 10.08};
  w.max_steps = 300;
  ClassicalPlanner planner(p);
  *backup_steps = 0;
  return drive_on_truth(w, 5, planner, [&](const Twist& t) { *backup_steps += t.v_mps < 0; }).outcome;
}

TEST(ClassicalPlanner, BacksUpWhenItMakesNoProgressAndThenPassesTheGap) {
  ClassicalParams off;
  off.stuck_window_s = 0;
  int backups = 0;
  ASSERT_EQ(drive_at_gap(off, &backups), sim::Outcome::kTimeout) << "the fixture is no dead lock";
  EXPECT_EQ(backups, 0);
  EXPECT_EQ(drive_at_gap(ClassicalParams{}, &backups), sim::Outcome::kGoal);
  EXPECT_GT(backups, 0);
}

// A robot of 0.3 m radius (0.6 m wide) before a 0.56 m gap it cannot pass: planned with its
// own footprint it stays clear of the jambs; planned as a Turtlebot2 (0.177 m) it drives in.
sim::StepResult drive_wide_robot_at_gap(double planned_radius_m) {
  sim::WorldSpec w = sim::testing::open_room();
  w.walls = {{{12.0, 0.0}, {12.0, 9.8}, 0.1}, {{12.0, 10.36}, {12.0, 20.0}, 0.1}};
  w.robot.radius_m = 0.3;
  w.robot.start = {10.8, 10.08, 0.0};
  w.goal.position = {14.0, 10.08};
  w.max_steps = 200;
  PlannerParams p;
  p.mode = PlannerMode::kClassical;
  p.robot_radius_m = planned_radius_m;
  const auto planner = make_planner(p);
  return drive_on_truth(w, 5, *planner, [](const Twist&) {});
}

TEST(MakePlanner, TheClassicalPlannerTakesTheRobotsFootprint) {
  const sim::StepResult turtlebot = drive_wide_robot_at_gap(0.177);
  ASSERT_EQ(turtlebot.outcome, sim::Outcome::kCollision) << "the fixture lets the wide robot through";
  EXPECT_EQ(turtlebot.collided_with.rfind("walls", 0), 0u) << turtlebot.collided_with;
  const sim::StepResult own = drive_wide_robot_at_gap(0.3);
  EXPECT_NE(own.outcome, sim::Outcome::kCollision) << own.collided_with;
  PlannerParams bad;
  bad.mode = PlannerMode::kClassical;
  bad.robot_radius_m = 0.0;
  EXPECT_THROW(make_planner(bad), std::invalid_argument);
}

// Held to limits below its cruising speed and turn rate, the classical planner never commands
// more than they allow, and still drives.
TEST(MakePlanner, TheClassicalPlannerAndTheGoalSeekerKeepToTheRobotsLimits) {
  for (const PlannerMode mode : {PlannerMode::kClassical, PlannerMode::kGoalSeeker}) {
    SCOPED_TRACE(to_string(mode));
    const auto fastest = [mode](double max_speed_mps, double max_yaw_rate_radps) {
      PlannerParams p;
      p.mode = mode;
      p.max_speed_mps = max_speed_mps;
      p.max_yaw_rate_radps = max_yaw_rate_radps;
      const auto planner = make_planner(p);
      Twist most{0.0, 0.0};
      drive_on_truth(crossing(), 3, *planner, [&](const Twist& t) {
        most.v_mps = std::max(most.v_mps, std::abs(t.v_mps));
        most.omega_radps = std::max(most.omega_radps, std::abs(t.omega_radps));
      });
      return most;
    };
    const Twist free = fastest(0.7, 3.14);
    ASSERT_GT(free.v_mps, 0.3) << "the fixture never drives faster than the limits under test";
    ASSERT_GT(free.omega_radps, 0.3);
    const Twist held = fastest(0.3, 0.3);
    EXPECT_LE(held.v_mps, 0.3);
    EXPECT_LE(held.omega_radps, 0.3);
    EXPECT_GT(held.v_mps, 0.0);
  }
}

// Networks on the wait table whose greedy action is always 10, stop (tests/data/models/make.py).
const std::string kTestModels = std::string(ACTIVESLAM_TEST_DATA_DIR) + "/models/";

TEST(D3qnPlanner, DrivesTheCardsActionTable) {
  const sim::WorldSpec w = sim::testing::open_room();
  sim::Simulator sim(w, 1);
  D3qnPlanner planner(kTestModels + "wait_stop_goal.onnx");
  ASSERT_EQ(planner.card().action_set, policy::ActionSet::kWait);
  const Decision d = planner.decide({sim.scan(), w.lidar.X_RL, sim.ground_truth().X_WR, w.goal.position});
  EXPECT_EQ(d.mode, "d3qn");
  EXPECT_EQ(d.q_values.size(), 13u);
  EXPECT_EQ(d.action, 10);
  EXPECT_EQ(d.twist.v_mps, 0.0);  // stop, where the paper's table has no action 10
  EXPECT_EQ(d.twist.omega_radps, 0.0);
  // A paper network's index is the paper's action.
  D3qnPlanner paper("d3qn_goal");
  const Decision p = paper.decide({sim.scan(), w.lidar.X_RL, sim.ground_truth().X_WR, w.goal.position});
  ASSERT_GE(p.action, 0);
  ASSERT_LT(p.action, policy::kNumActions);
  EXPECT_EQ(p.twist.v_mps, policy::kActions[static_cast<size_t>(p.action)].v_mps);
  EXPECT_EQ(p.twist.omega_radps, policy::kActions[static_cast<size_t>(p.action)].omega_radps);
}

TEST(HybridPlanner, TheAvoidanceNetworkDrivesItsCardsTable) {
  // A cylinder 0.55 m ahead: within avoid_distance_m, so the network decides.
  sim::WorldSpec w = sim::testing::open_room();
  w.obstacles = {sim::testing::cylinder(10.7, 10.0, 0.15)};
  sim::Simulator sim(w, 1);
  HybridPlanner planner(kTestModels + "wait_stop_paper.onnx", HybridParams{});
  const Decision d = planner.decide({sim.scan(), w.lidar.X_RL, sim.ground_truth().X_WR, w.goal.position});
  EXPECT_EQ(d.mode, "hybrid/avoid");
  EXPECT_EQ(d.action, 10);
  EXPECT_EQ(d.twist.v_mps, 0.0);
  EXPECT_EQ(d.twist.omega_radps, 0.0);
  // Nothing near: the path follower, on the paper's ten.
  w.obstacles.clear();
  sim::Simulator open(w, 1);
  HybridPlanner follower(kTestModels + "wait_stop_paper.onnx", HybridParams{});
  const Decision f = follower.decide({open.scan(), w.lidar.X_RL, open.ground_truth().X_WR, w.goal.position});
  EXPECT_EQ(f.mode, "hybrid/path");
  ASSERT_GE(f.action, 0);
  ASSERT_LT(f.action, policy::kNumActions);
  EXPECT_GT(f.twist.v_mps, 0.0);
  EXPECT_EQ(f.twist.omega_radps, policy::kActions[static_cast<size_t>(f.action)].omega_radps);
}

// Camera mode pairs only with a camera-trained network in the d3qn mode, and the other way
// round: a network would otherwise steer on a scan shaped unlike any it was trained on.
TEST(MakePlanner, SensorAndNetworkMustAgree) {
  PlannerParams p;
  p.sensor = sensors::SensorKind::kCamera;
  p.mode = PlannerMode::kHybrid;
  EXPECT_THROW(make_planner(p), std::invalid_argument);
  p.mode = PlannerMode::kD3qn;
  p.model = "d3qn_goal";
  try {
    make_planner(p);
    FAIL() << "a lidar network in camera mode";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("observation.sensor"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lidar"), std::string::npos) << e.what();
  }
  p.sensor = sensors::SensorKind::kLidar;
  EXPECT_NE(make_planner(p), nullptr);
}

}  // namespace
}  // namespace activeslam::nav
