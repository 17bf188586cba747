// NavNode on the in-process bus: ticks once per step, ignores repeats, reads no ground truth,
// and stops the robot when its inputs go stale.
#include <gtest/gtest.h>

#include "common/scans.hpp"
#include "common/worlds.hpp"
#include "activeslam/node/nav_node.hpp"
#include "activeslam/bus/channels.hpp"
#include "activeslam/sim/simulator.hpp"
#include "activeslam/sim/world_io.hpp"

namespace activeslam::node {
namespace {

namespace ch = bus::channel;

sensors::LaserScan open_scan(std::int64_t utime) { return test::open_scan(8, utime); }

activeslam::goal_t goal_at(double x_m, double y_m) {
  activeslam::goal_t g;
  g.utime = 0;
  g.x_m = x_m;
  g.y_m = y_m;
  g.tolerance_m = 0.3;
  g.frame_id = "map";
  return g;
}

struct Rig {
  bus::Bus bus{bus::kInProcessUrl};
  std::int64_t clock = 0;
  std::vector<activeslam::velocity_command_t> cmds;
  std::vector<activeslam::policy_decision_t> policies;
  std::unique_ptr<NavNode> node;

  explicit Rig(bool live) {
    node = std::make_unique<NavNode>(bus, NavParams{},
                                     live ? std::function<std::int64_t()>([this] { return clock; })
                                          : std::function<std::int64_t()>());
    bus.subscribe<activeslam::velocity_command_t>(
        ch::kCmdVel, [this](const activeslam::velocity_command_t& c) { cmds.push_back(c); });
    bus.subscribe<activeslam::policy_decision_t>(
        ch::kPolicy, [this](const activeslam::policy_decision_t& p) { policies.push_back(p); });
    bus.publish(ch::kGoal, goal_at(4, 0));
    bus.publish(ch::kInitialPose, bus::make_pose(0, {0, 0, 0}, {}, 0, 0));
  }

  void send_step(std::int64_t utime) {
    bus.publish(ch::kScan, bus::to_lcm(open_scan(utime), 0.2));
    sensors::OdometryReading o;
    o.utime = utime;
    bus.publish(ch::kOdom, bus::to_lcm(o));
    bus.handle_pending();
  }
};

TEST(NavNode, AnswersEachStepOnceWithItsUtime) {
  Rig rig(false);
  rig.send_step(0);
  const auto first = rig.cmds;
  rig.send_step(0);  // a repeat: the simulator did not get the answer; it is sent again
  rig.send_step(200000);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_GE(rig.cmds.size(), 3u);
  for (size_t i = 1; i + 1 < rig.cmds.size(); ++i) {
    EXPECT_EQ(rig.cmds[i].utime, 0);
    EXPECT_EQ(rig.cmds[i].v_mps, first[0].v_mps);
  }
  EXPECT_EQ(rig.cmds.back().utime, 200000);
  EXPECT_GT(rig.cmds[0].v_mps, 0.0);  // free way to the goal straight ahead
  EXPECT_EQ(rig.node->ticks(), 2u);
  EXPECT_EQ(rig.policies.at(0).mode, "goal_seeker");
}

TEST(NavNode, WaitsForAGoalAndAnInitialPose) {
  bus::Bus b(bus::kInProcessUrl);
  NavNode node(b, NavParams{});
  int cmds = 0;
  b.subscribe<activeslam::velocity_command_t>(ch::kCmdVel, [&](const auto&) { ++cmds; });
  sensors::OdometryReading o;
  b.publish(ch::kOdom, bus::to_lcm(o));
  b.handle_pending();
  EXPECT_EQ(cmds, 0);
  EXPECT_EQ(node.ticks(), 0u);
}

TEST(NavNode, StaleInputsStopTheRobotAndFreshOnesResume) {
  Rig rig(true);
  rig.clock = 1000000;
  rig.send_step(0);
  EXPECT_FALSE(rig.node->check_inputs());
  ASSERT_EQ(rig.cmds.size(), 1u);
  rig.clock += 600000;  // 0.6 s without scans or odometry
  EXPECT_TRUE(rig.node->check_inputs());
  rig.bus.handle_pending();
  ASSERT_EQ(rig.cmds.size(), 2u);
  EXPECT_EQ(rig.cmds[1].v_mps, 0.0);
  EXPECT_EQ(rig.cmds[1].omega_radps, 0.0);
  EXPECT_EQ(rig.policies.back().mode, "stale_input");
  rig.clock += 50000;  // still stale, but a zero command went out 50 ms ago
  EXPECT_TRUE(rig.node->check_inputs());
  rig.bus.handle_pending();
  EXPECT_EQ(rig.cmds.size(), 2u);
  rig.send_step(200000);
  EXPECT_FALSE(rig.node->check_inputs());
  rig.bus.handle_pending();
  EXPECT_GT(rig.cmds.back().v_mps, 0.0);
}

}  // namespace
}  // namespace activeslam::node

namespace activeslam::node {
namespace {

namespace ch = bus::channel;

// The planner knows the robot's pose only from POSE messages: whoever sends them.
TEST(PlannerNode, SteersOnThePoseMessagesItReceives) {
  bus::Bus b(bus::kInProcessUrl);
  PlannerNode planner(b, NavParams{});
  std::vector<activeslam::velocity_command_t> cmds;
  b.subscribe<activeslam::velocity_command_t>(ch::kCmdVel, [&](const auto& c) { cmds.push_back(c); });
  b.publish(ch::kGoal, goal_at(0, 5));
  sensors::OdometryReading o;  // the same odometry both times: it must not be what steers
  o.utime = 0;
  b.publish(ch::kScan, bus::to_lcm(open_scan(0), 0.2));
  b.publish(ch::kOdom, bus::to_lcm(o));
  b.publish(ch::kPose, bus::make_pose(0, {0, 0, 0}, {}, 0, 0));  // facing +x: goal on the left
  o.utime = 200000;
  b.publish(ch::kScan, bus::to_lcm(open_scan(200000), 0.2));
  b.publish(ch::kOdom, bus::to_lcm(o));
  b.publish(ch::kPose, bus::make_pose(200000, {0, 0, kPi}, {}, 0, 0));  // facing -x: on the right
  b.handle_pending();
  ASSERT_EQ(cmds.size(), 2u);
  EXPECT_GT(cmds[0].omega_radps, 0.3);
  EXPECT_LT(cmds[1].omega_radps, -0.3);
  EXPECT_EQ(planner.ticks(), 2u);
}

// Step k of a drive with an obstacle close behind on the right. The odometry frame is not
// the map frame, so frames moved with the pose instead of the step's odometry read differently.
constexpr std::int64_t kStep_us = 200000;
sensors::LaserScan step_scan(int k) {
  sensors::LaserScan s = open_scan(k * kStep_us);
  s.ranges_m.assign(360, 1.5f + 0.1f * static_cast<float>(k % 3));
  s.angle_increment_rad = 2 * kPi / 360;
  for (int i = 0; i < 60; ++i) s.ranges_m[static_cast<size_t>(i)] = 0.6f;
  return s;
}
sensors::OdometryReading step_odom(int k) {
  sensors::OdometryReading o;
  o.utime = k * kStep_us;
  o.X_OR = {3.0 + 0.08 * k, -2.0, 1.0 + 0.1 * k};
  return o;
}
activeslam::pose_estimate_t step_pose(int k) {
  return bus::make_pose(k * kStep_us, {0.08 * k, 0, 0.25 * k}, {}, 0, 0);
}

// A PlannerNode on d3qn_goal (motion-compensated frames), keeping each decision's Q-values.
struct D3qnRig {
  bus::Bus b{bus::kInProcessUrl};
  PlannerNode planner{b, [] {
                        NavParams p;
                        p.planner.mode = nav::PlannerMode::kD3qn;
                        return p;
                      }()};
  std::vector<std::vector<float>> q;
  D3qnRig() {
    planner.on_command = [this](const activeslam::velocity_command_t&, const nav::Decision& d) {
      q.push_back(d.q_values);
    };
    b.publish(ch::kGoal, goal_at(4, 1));
  }
};

TEST(PlannerNode, ALateRepeatOfOlderOdometryDoesNotChangeTheDecision) {
  // Over UDP a re-published older ODOM can arrive after the newer one. The motion-compensated
  // frames must still use the step's own odometry.
  auto run = [](bool late_repeats) {
    D3qnRig rig;
    for (int k = 0; k < 8; ++k) {
      rig.b.publish(ch::kScan, bus::to_lcm(step_scan(k), 0.2));
      rig.b.publish(ch::kOdom, bus::to_lcm(step_odom(k)));
      if (late_repeats && k > 0) rig.b.publish(ch::kOdom, bus::to_lcm(step_odom(k - 1)));
      rig.b.publish(ch::kPose, step_pose(k));
      rig.b.handle_pending();
    }
    return rig.q;
  };
  const auto in_order = run(false);
  const auto with_repeats = run(true);
  ASSERT_EQ(in_order.size(), 8u);
  ASSERT_EQ(with_repeats.size(), 8u);
  ASSERT_EQ(in_order[0].size(), 10u);
  for (size_t k = 0; k < 8; ++k) EXPECT_EQ(in_order[k], with_repeats[k]) << "step " << k;
}

TEST(PlannerNode, WaitsForTheStepsOdometryWhateverOrderItsMessagesComeIn) {
  // Over UDP the planner's SCAN, POSE and ODOM of one step come from two processes, in any
  // order (activeslam_nav starting while the simulator repeats its first step gave POSE,
  // SCAN, then ODOM). The decisions must be those of the in-process order.
  enum class Order { kScanOdomPose, kPoseScanOdom, kScanPoseOdom };
  auto run = [](Order order) {
    D3qnRig rig;
    for (int k = 0; k < 6; ++k) {
      auto scan = [&] { rig.b.publish(ch::kScan, bus::to_lcm(step_scan(k), 0.2)); };
      auto odom = [&] { rig.b.publish(ch::kOdom, bus::to_lcm(step_odom(k))); };
      auto pose = [&] { rig.b.publish(ch::kPose, step_pose(k)); };
      if (order == Order::kScanOdomPose) { scan(); odom(); pose(); }
      if (order == Order::kPoseScanOdom) { pose(); scan(); odom(); }
      if (order == Order::kScanPoseOdom) { scan(); pose(); odom(); }
      rig.b.handle_pending();
    }
    EXPECT_EQ(rig.planner.ticks(), 6u);
    return rig.q;
  };
  const auto ref = run(Order::kScanOdomPose);
  ASSERT_EQ(ref.size(), 6u);
  ASSERT_EQ(ref[0].size(), 10u);
  for (Order o : {Order::kPoseScanOdom, Order::kScanPoseOdom}) {
    const auto q = run(o);
    ASSERT_EQ(q.size(), 6u);
    for (size_t k = 0; k < 6; ++k) EXPECT_EQ(q[k], ref[k]) << "order " << int(o) << " step " << k;
  }
}

TEST(PlannerNode, WithoutTheStepsOdometryNoCommandGoesOut) {
  bus::Bus b(bus::kInProcessUrl);
  PlannerNode planner(b, NavParams{});
  int cmds = 0;
  b.subscribe<activeslam::velocity_command_t>(ch::kCmdVel, [&](const auto&) { ++cmds; });
  b.publish(ch::kGoal, goal_at(0, 5));
  sensors::OdometryReading o;
  o.utime = 200000;  // another step's
  b.publish(ch::kOdom, bus::to_lcm(o));
  b.publish(ch::kScan, bus::to_lcm(open_scan(0), 0.2));
  b.publish(ch::kPose, bus::make_pose(0, {0, 0, 0}, {}, 0, 0));
  b.handle_pending();
  EXPECT_EQ(cmds, 0);
  o.utime = 0;
  b.publish(ch::kOdom, bus::to_lcm(o));
  b.handle_pending();
  EXPECT_EQ(cmds, 1);
  EXPECT_EQ(planner.ticks(), 1u);
}

TEST(SlamNode, PublishesAPoseForEveryStepAndAMapOncePerSecond) {
  bus::Bus b(bus::kInProcessUrl);
  NavParams p;
  p.estimator = slam::EstimatorKind::kDeadReckoning;  // no map: MAP stays silent
  SlamNode slam(b, p);
  int poses = 0, maps = 0;
  b.subscribe<activeslam::pose_estimate_t>(ch::kPose, [&](const auto&) { ++poses; });
  b.subscribe<activeslam::occupancy_grid_t>(ch::kMap, [&](const auto&) { ++maps; });
  b.publish(ch::kInitialPose, bus::make_pose(0, {1, 1, 0}, {}, 0, 0));
  for (int k = 0; k < 10; ++k) {
    b.publish(ch::kScan, bus::to_lcm(open_scan(k * 200000), 0.2));
    sensors::OdometryReading o;
    o.utime = k * 200000;
    o.X_OR = {0.05 * k, 0, 0};
    b.publish(ch::kOdom, bus::to_lcm(o));
  }
  b.handle_pending();
  EXPECT_EQ(poses, 10);
  EXPECT_EQ(maps, 0);
  EXPECT_NEAR(slam.estimates().back().X_MR.x, 1.45, 1e-12);

  bus::Bus b2(bus::kInProcessUrl);
  NavParams q;  // rbpf builds a map
  SlamNode rbpf(b2, q);
  int maps2 = 0;
  b2.subscribe<activeslam::occupancy_grid_t>(ch::kMap, [&](const auto& m) {
    EXPECT_EQ(m.num_cells, m.width * m.height);
    ++maps2;
  });
  b2.publish(ch::kInitialPose, bus::make_pose(0, {1, 1, 0}, {}, 0, 0));
  for (int k = 0; k < 11; ++k) {  // 2 s of sensor time
    sensors::LaserScan s = open_scan(k * 200000);
    s.ranges_m.assign(360, 2.0f);
    s.angle_increment_rad = 2 * kPi / 360;
    b2.publish(ch::kScan, bus::to_lcm(s, 0.2));
    sensors::OdometryReading o;
    o.utime = k * 200000;
    b2.publish(ch::kOdom, bus::to_lcm(o));
    b2.handle_pending();
  }
  EXPECT_EQ(maps2, 3);  // at 0, 1 and 2 s
}

// The robot is carried out of its room into a corridor: the SLAM node says on EVENT that
// the scans have stopped fitting the map, once.
TEST(SlamNode, AnnouncesADivergenceOnEvent) {
  sim::WorldSpec w = sim::load_world_file(sim::resolve_world_path("four_static"));
  bus::Bus b(bus::kInProcessUrl);
  NavParams p;
  p.X_RL = w.lidar.X_RL;
  SlamNode slam(b, p);
  std::vector<activeslam::episode_event_t> events;
  b.subscribe<activeslam::episode_event_t>(ch::kEvent, [&](const auto& e) { events.push_back(e); });
  b.publish(ch::kInitialPose, bus::make_pose(0, w.robot.start, {}, 0, 0));
  std::int64_t utime = 0;
  auto drive = [&](sim::Simulator& sim, int steps) {
    for (int k = 0; k < steps; ++k, utime += 200000) {
      sensors::LaserScan s = sim.scan();
      s.utime = utime;
      sensors::OdometryReading o = sim.odometry();
      o.utime = utime;
      b.publish(ch::kScan, bus::to_lcm(s, w.dt_s));
      b.publish(ch::kOdom, bus::to_lcm(o));
      b.handle_pending();
      sim.step({0.05, 0.5});
    }
  };
  sim::Simulator room(w, 1);
  drive(room, 60);
  EXPECT_TRUE(events.empty());
  const sim::WorldSpec corridor = test::corridor_like(w);
  sim::Simulator away(corridor, 2);
  drive(away, 80);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].type, activeslam::episode_event_t::SLAM_DIVERGED);
  EXPECT_EQ(bus::check_message(events[0]), "");
  EXPECT_NE(events[0].detail.find("fitted the map"), std::string::npos) << events[0].detail;
}

// The paper's walker crosses in front of a robot that turns on the spot (a scan goes into the
// maps every 0.35 rad turned). Each MAP is searched for occupied cells on the walker's line,
// where nothing stands: with the movers' returns withheld from the filter there are few.
TEST(SlamNode, KeepsAWalkingPersonOutOfTheMap) {
  const sim::WorldSpec w = sim::load_world_file(sim::resolve_world_path("dynamic"));
  const size_t person = 2;
  ASSERT_EQ(w.obstacles[person].type, sim::ObstacleType::kPerson);
  auto cells_on_person = [&](bool without_movers, std::uint64_t* mover_beams) {
    bus::Bus b(bus::kInProcessUrl);
    NavParams p;
    p.X_RL = w.lidar.X_RL;
    p.slam_without_movers = without_movers;
    SlamNode slam(b, p);
    sim::Simulator sim(w, 3);
    const double line_x = w.obstacles[person].path.front().x;
    const double line_y0 = w.obstacles[person].path.front().y, line_y1 = w.obstacles[person].path.back().y;
    int on_person = 0;
    b.subscribe<activeslam::occupancy_grid_t>(ch::kMap, [&](const activeslam::occupancy_grid_t& m) {
      int before = on_person;
      for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) {
          const Vec2 c{m.origin_x_m + (x + 0.5) * m.resolution_m, m.origin_y_m + (y + 0.5) * m.resolution_m};
          on_person += m.cells[static_cast<size_t>(y * m.width + x)] >= 65 && std::abs(c.x - line_x) < 0.35 &&
                       c.y > line_y0 && c.y < line_y1;
        }
      if (std::getenv("DBGT")) { const auto& X = sim.ground_truth().obstacles[person].X_WO; std::fprintf(stderr, "map t=%.1f cells=%d person=(%.2f,%.2f) robot yaw=%.0f\n", m.utime*1e-6, on_person-before, X.x, X.y, sim.ground_truth().X_WR.yaw*57.3); }
    });
    b.publish(ch::kInitialPose, bus::make_pose(0, w.robot.start, {}, 0, 0));
    for (int k = 0; k < 150; ++k) {
      sensors::LaserScan s = sim.scan();
      s.utime = k * 200000;
      sensors::OdometryReading o = sim.odometry();
      o.utime = s.utime;
      b.publish(ch::kScan, bus::to_lcm(s, w.dt_s));
      b.publish(ch::kOdom, bus::to_lcm(o));
      b.handle_pending();
      sim.step({0.0, 0.3});
    }
    *mover_beams = slam.mover_beams();
    return on_person;
  };
  std::uint64_t beams_kept = 0, beams_withheld = 0;
  const int kept = cells_on_person(false, &beams_kept);
  const int withheld = cells_on_person(true, &beams_withheld);
  EXPECT_EQ(beams_kept, 0u);
  EXPECT_GT(beams_withheld, 300u);
  EXPECT_GT(kept, 20);
  EXPECT_LT(withheld, kept / 5) << "kept " << kept << " beams " << beams_withheld;
}

}  // namespace
}  // namespace activeslam::node
