// node::RobotController, driven by a fake clock on the in-process bus: the guarantees
// activeslam_robot gives whatever the planner asks (watchdog, arrival, emergency stop,
// limits, shutdown), with planning inline; and with planning on its own thread, a SLAM
// update that does not return does not hold any of them up.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>
#include <limits>

#include "common/scans.hpp"
#include "activeslam/bus/channels.hpp"
#include "activeslam/bus/messages.hpp"
#include "activeslam/node/robot_controller.hpp"

namespace activeslam::node {
namespace {

namespace ch = bus::channel;
namespace fs = std::filesystem;
using Event = activeslam::episode_event_t;

constexpr std::int64_t kPeriodUs = 200000;  // 5 Hz, RobotConfig's default

/// 72 beams all round; `ahead_m`: the range of the beams within ±20° of straight ahead.
sensors::LaserScan scan_at(std::int64_t utime, float ahead_m = std::numeric_limits<float>::infinity()) {
  sensors::LaserScan s = test::open_scan(72, utime);
  for (int i = 0; i < 72; ++i)
    if (std::abs(s.angle_min_rad + i * s.angle_increment_rad) <= 20 * kPi / 180) s.ranges_m[i] = ahead_m;
  return s;
}

struct Rig {
  bus::Bus bus{bus::kInProcessUrl};
  std::atomic<std::int64_t> now_us{5'000'000};  // read by the planning thread too
  std::vector<activeslam::velocity_command_t> cmds;
  std::vector<Event> events;
  RobotConfig cfg;
  std::unique_ptr<RobotController> ctl;

  explicit Rig(const std::string& name) {
    cfg.mode = nav::PlannerMode::kGoalSeeker;  // no network: the guarantees do not depend on the planner
    cfg.particles = 5;
    cfg.map_dir = (fs::path(testing::TempDir()) / ("robot_controller_" + name)).string();
    fs::remove_all(cfg.map_dir);
    fs::create_directories(cfg.map_dir);
    bus.subscribe<activeslam::velocity_command_t>(
        cfg.channels.cmd_vel, [this](const activeslam::velocity_command_t& c) { cmds.push_back(c); });
    bus.subscribe<Event>(cfg.channels.event, [this](const Event& e) { events.push_back(e); });
  }
  /// Both clocks fake; the wall clock is µs since the epoch, `wall_offset_us` ahead of the
  /// monotonic one (a test may step it).
  std::int64_t wall_offset_us = 1'800'000'000'000'000;
  /// Called before the controller goes (a test that holds the planning thread lets it go).
  std::function<void()> on_teardown;
  ~Rig() {
    if (on_teardown) on_teardown();
  }
  void start(PlanningThread planning = PlanningThread::kInline, std::function<void()> after_slam_update = {}) {
    NavParams params = robot_nav_params(cfg);
    params.after_slam_update = std::move(after_slam_update);
    ctl = std::make_unique<RobotController>(
        bus, cfg, params, [this] { return now_us + wall_offset_us; }, [this] { return now_us.load(); }, true,
        planning);
  }

  /// The drivers' SCAN and ODOM at now, the robot standing at the origin.
  std::int64_t last_sense_us = 0;
  void sense(float ahead_m = std::numeric_limits<float>::infinity()) {
    last_sense_us = now_us;
    bus.publish(cfg.channels.scan, bus::to_lcm(scan_at(now_us, ahead_m), 0.1));
    sensors::OdometryReading o;
    o.utime = now_us;
    bus.publish(cfg.channels.odom, bus::to_lcm(o));
    bus.handle_pending();
  }
  /// Time to the next due cycle, and the cycle.
  void cycle() {
    now_us += std::max<std::int64_t>(0, ctl->until_next_cycle_us());
    ctl->cycle();
    bus.handle_pending();
  }
  /// One period of a live robot: fresh sensors, then the control cycle.
  void step(float ahead_m = std::numeric_limits<float>::infinity()) {
    now_us += kPeriodUs - 1000;
    sense(ahead_m);
    cycle();
  }
  /// A goal straight ahead, then `periods` live periods toward it.
  void drive(double goal_x_m, int periods) {
    ctl->send_goal(goal_x_m, 0.0);
    for (int i = 0; i < periods; ++i) step();
  }
  int count(std::int8_t type) const {
    return static_cast<int>(std::count_if(events.begin(), events.end(), [type](const Event& e) { return e.type == type; }));
  }
};

TEST(RobotController, PlansWithTheFootprintAndLimitsTheSafetyFilterGuards) {
  RobotConfig cfg;
  cfg.mode = nav::PlannerMode::kClassical;
  cfg.safety.robot_radius_m = 0.25;
  cfg.safety.max_v_mps = 0.3;
  cfg.safety.max_omega_radps = 0.8;
  const NavParams params = robot_nav_params(cfg);
  EXPECT_EQ(params.planner.robot_radius_m, 0.25);
  EXPECT_EQ(params.planner.max_speed_mps, 0.3);
  EXPECT_EQ(params.planner.max_yaw_rate_radps, 0.8);
}

TEST(RobotController, WatchdogStopsUntilFreshInputsThenDrivesToTheGoal) {
  Rig rig("watchdog");
  rig.start();
  rig.ctl->send_goal(3.0, 0.0);
  rig.bus.handle_pending();
  for (int i = 0; i < 3; ++i) rig.cycle();  // nothing from the drivers for 0.6 s
  ASSERT_EQ(rig.cmds.size(), 3u);
  for (const auto& c : rig.cmds) EXPECT_EQ(c.v_mps, 0.0);
  EXPECT_EQ(rig.count(Event::STALE_INPUT), 1);
  for (int i = 0; i < 5; ++i) rig.step();
  EXPECT_EQ(rig.count(Event::RESUMED), 1);
  EXPECT_GT(rig.cmds.back().v_mps, 0.0);  // the free way to the goal straight ahead
  // The drivers go quiet: after the stale timeout the robot is commanded to stand.
  for (int i = 0; i < 4; ++i) rig.cycle();
  EXPECT_EQ(rig.cmds.back().v_mps, 0.0);
  EXPECT_EQ(rig.cmds.back().omega_radps, 0.0);
  EXPECT_EQ(rig.count(Event::STALE_INPUT), 2);
  EXPECT_EQ(rig.ctl->stats().cycles, 12u);
  EXPECT_EQ(rig.ctl->stats().latency_ms.size(), 5u);  // one decision per fresh scan
}

TEST(RobotController, TheStaleStopGoesOutWhenTheTimeoutPassesNotAtTheNextCycle) {
  Rig rig("stale_between");
  rig.start();
  rig.drive(3.0, 5);
  ASSERT_GT(rig.cmds.back().v_mps, 0.0);
  // The drivers go quiet. A cycle inside the timeout still drives.
  rig.cycle();
  ASSERT_LT(rig.now_us - rig.last_sense_us, static_cast<std::int64_t>(rig.cfg.stale_timeout_s * 1e6) - 1000);
  EXPECT_GT(rig.cmds.back().v_mps, 0.0);
  const size_t before = rig.cmds.size();
  const auto timeout_us = static_cast<std::int64_t>(rig.cfg.stale_timeout_s * 1e6);
  // Just short of the timeout since the last input: nothing is sent between cycles.
  rig.now_us = rig.last_sense_us + timeout_us - 500;
  rig.ctl->poll();
  rig.bus.handle_pending();
  EXPECT_EQ(rig.cmds.size(), before);
  // Just past it, though the next cycle is not due: zero velocity and the event now.
  rig.now_us = rig.last_sense_us + timeout_us + 500;  // the cycle is due 1 ms after it
  ASSERT_GT(rig.ctl->until_next_cycle_us(), 0);
  rig.ctl->poll();
  rig.bus.handle_pending();
  ASSERT_EQ(rig.cmds.size(), before + 1);
  EXPECT_EQ(rig.cmds.back().v_mps, 0.0);
  EXPECT_EQ(rig.cmds.back().omega_radps, 0.0);
  EXPECT_EQ(rig.count(Event::STALE_INPUT), 1);
  rig.cycle();  // and the cycles stay at zero, with no second event
  EXPECT_EQ(rig.cmds.back().v_mps, 0.0);
  EXPECT_EQ(rig.count(Event::STALE_INPUT), 1);
}

TEST(RobotController, AccelerationLimitRampsTheSpeedUp) {
  Rig rig("limits");
  rig.cfg.safety.max_accel_mps2 = 0.5;
  rig.start();
  rig.ctl->send_goal(5.0, 0.0);
  std::vector<double> v;
  for (int i = 0; i < 6; ++i) {
    rig.step();
    v.push_back(rig.cmds.back().v_mps);
  }
  // Each period (0.2 s) may add at most 0.5 m/s² x 0.2 s = 0.1 m/s, and never past max_v.
  for (size_t i = 1; i < v.size(); ++i) {
    EXPECT_LE(v[i] - v[i - 1], 0.1 + 1e-9) << "cycle " << i;
    EXPECT_LE(v[i], rig.cfg.safety.max_v_mps + 1e-9);
  }
  EXPECT_GT(v.back(), 0.15);
}

TEST(RobotController, EmergencyStopForAnObstacleInsideTheStopDistance) {
  Rig rig("estop");
  rig.start();
  rig.drive(3.0, 4);
  ASSERT_GT(rig.cmds.back().v_mps, 0.0);
  const size_t before = rig.cmds.size();
  rig.now_us += kPeriodUs - 1000;
  rig.sense(0.25f);  // a return 0.25 m from the lidar: 0.07 m from the footprint
  // Stopped on the scan's arrival, before the next cycle is due.
  ASSERT_EQ(rig.cmds.size(), before + 1);
  EXPECT_EQ(rig.cmds.back().v_mps, 0.0);
  EXPECT_EQ(rig.count(Event::EMERGENCY_STOP), 1);
  rig.cycle();
  EXPECT_LE(rig.cmds.back().v_mps, 0.0);
  EXPECT_EQ(rig.count(Event::EMERGENCY_STOP), 1);
  EXPECT_EQ(rig.ctl->stats().emergency_stops, 1u);
  rig.step(0.25f);  // still there: the same stop, not a second event
  EXPECT_EQ(rig.count(Event::EMERGENCY_STOP), 1);
}

TEST(RobotController, StandsStillAtTheGoal) {
  Rig rig("arrival");
  rig.start();
  // 0.2 m ahead: within the robot's 0.3 m goal tolerance, though not within the goal's own
  // 0.05 m, so the planner still asks to drive there.
  activeslam::goal_t g;
  g.utime = rig.now_us;
  g.x_m = 0.2;
  g.y_m = 0.0;
  g.tolerance_m = 0.05;
  g.frame_id = "map";
  rig.bus.publish(rig.cfg.channels.goal, g);
  for (int i = 0; i < 4; ++i) rig.step();
  ASSERT_FALSE(rig.ctl->stats().latency_ms.empty());  // the planner decided
  EXPECT_EQ(rig.count(Event::GOAL), 1);  // once, not every cycle
  for (size_t i = 1; i < rig.cmds.size(); ++i) {
    EXPECT_EQ(rig.cmds[i].v_mps, 0.0);
    EXPECT_EQ(rig.cmds[i].omega_radps, 0.0);
  }
}

TEST(RobotController, ShutdownStopsSavesTheMapAndSendsZeroLast) {
  Rig rig("shutdown");
  rig.start();
  rig.drive(3.0, 6);
  ASSERT_GT(rig.cmds.back().v_mps, 0.0);
  const size_t before = rig.cmds.size();
  rig.ctl->shutdown();
  rig.bus.handle_pending();
  ASSERT_EQ(rig.cmds.size(), before + 2);
  EXPECT_EQ(rig.cmds[before].v_mps, 0.0);
  EXPECT_EQ(rig.cmds.back().v_mps, 0.0);
  EXPECT_EQ(rig.cmds.back().omega_radps, 0.0);
  ASSERT_FALSE(rig.events.empty());
  EXPECT_EQ(rig.events.back().type, Event::SHUTDOWN);
  for (const char* f : {"map.pgm", "map.yaml", "map.png", "trajectory.tum"})
    EXPECT_TRUE(fs::exists(fs::path(rig.cfg.map_dir) / f)) << f;
  EXPECT_FALSE(fs::exists(fs::path(rig.cfg.map_dir) / ".saving" / "map.yaml"));
}

TEST(RobotController, SavesTheMapEveryPeriod) {
  Rig rig("periodic");
  rig.cfg.map_save_period_s = 0.5;
  rig.start();
  rig.drive(3.0, 2);
  EXPECT_FALSE(fs::exists(fs::path(rig.cfg.map_dir) / "trajectory.tum"));
  for (int i = 0; i < 2; ++i) rig.step();
  EXPECT_TRUE(fs::exists(fs::path(rig.cfg.map_dir) / "trajectory.tum"));
}

TEST(RobotController, AWallClockStepNeitherStallsNorBurstsTheLoop) {
  Rig rig("wallstep");
  rig.start();
  rig.drive(3.0, 3);
  rig.wall_offset_us -= 3600LL * 1000000;  // NTP sets the wall clock an hour back
  EXPECT_GT(rig.ctl->until_next_cycle_us(), 0);
  EXPECT_LE(rig.ctl->until_next_cycle_us(), kPeriodUs);
  const size_t before = rig.cmds.size();
  rig.cycle();
  EXPECT_EQ(rig.cmds.size(), before + 1);
  EXPECT_GT(rig.ctl->until_next_cycle_us(), 0);  // one cycle, then a period's wait again
  EXPECT_EQ(rig.ctl->stats().late_wakeups, 0u);
}

TEST(RobotController, CountsLateWakeUps) {
  Rig rig("late");
  rig.start();
  rig.cycle();
  rig.now_us += 3 * kPeriodUs;  // the process was not scheduled for three periods
  rig.ctl->cycle();
  EXPECT_EQ(rig.ctl->stats().late_wakeups, 1u);
  EXPECT_LE(rig.ctl->until_next_cycle_us(), 0);  // due again at once, not three periods back
  rig.ctl->cycle();
  EXPECT_GT(rig.ctl->until_next_cycle_us(), 0);
}

// SLAM held inside an update for as long as the test likes, on the planning thread.
struct HeldSlam {
  std::mutex mu;
  std::condition_variable cv;
  bool hold = false, inside = false;
  void after_update() {
    std::unique_lock<std::mutex> lock(mu);
    if (!hold) return;
    inside = true;
    cv.notify_all();
    cv.wait(lock, [this] { return !hold; });
    inside = false;
  }
  bool wait_inside() {
    std::unique_lock<std::mutex> lock(mu);
    return cv.wait_for(lock, std::chrono::seconds(20), [this] { return inside; });
  }
  void release() {
    {
      std::lock_guard<std::mutex> lock(mu);
      hold = false;
    }
    cv.notify_all();
  }
};

TEST(RobotController, KeepsItsGuaranteesWhileSlamIsStuckInAnUpdate) {
  HeldSlam slam;
  Rig rig("threaded");
  rig.on_teardown = [&slam] { slam.release(); };
  rig.start(PlanningThread::kOwn, [&slam] { slam.after_update(); });
  rig.ctl->send_goal(3.0, 0.0);
  rig.bus.handle_pending();
  // Driving: each step waits (real time, bounded) for the planning thread's decision.
  for (int i = 0; i < 50 && (rig.cmds.empty() || rig.cmds.back().v_mps <= 0.0); ++i) {
    rig.now_us += kPeriodUs - 1000;
    rig.sense();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    rig.cycle();
  }
  ASSERT_FALSE(rig.cmds.empty());
  ASSERT_GT(rig.cmds.back().v_mps, 0.0) << "the planning thread never decided";

  // SLAM does not come back from its next update.
  {
    std::lock_guard<std::mutex> lock(slam.mu);
    slam.hold = true;
  }
  rig.sense();
  ASSERT_TRUE(slam.wait_inside());
  const std::uint64_t decisions = rig.ctl->stats().latency_ms.size();

  // An obstacle inside the stop distance: stopped at the next cycle, with SLAM still inside.
  rig.step(0.25f);
  EXPECT_LE(rig.cmds.back().v_mps, 0.0);
  EXPECT_EQ(rig.count(Event::EMERGENCY_STOP), 1);
  // Fresh inputs but no plan for plan_timeout_s: zero velocity, and one event saying why.
  for (int i = 0; i < 6; ++i) rig.step();
  EXPECT_EQ(rig.cmds.back().v_mps, 0.0);
  EXPECT_EQ(rig.cmds.back().omega_radps, 0.0);
  EXPECT_EQ(rig.ctl->stats().stale_plan_stops, 1u);
  // The drivers go quiet: the watchdog stops the robot after the stale timeout.
  const int stale_before = rig.count(Event::STALE_INPUT);
  for (int i = 0; i < 4; ++i) rig.cycle();
  EXPECT_EQ(rig.count(Event::STALE_INPUT), stale_before + 1);
  EXPECT_EQ(rig.cmds.back().v_mps, 0.0);
  // Every cycle sent its command (and the stop its own), none of it waiting for a decision.
  EXPECT_EQ(rig.ctl->stats().latency_ms.size(), decisions);
  EXPECT_EQ(rig.ctl->stats().cycles + 1, rig.cmds.size());

  // The scans that queued up while SLAM was inside: only the newest is planned on.
  for (int i = 0; i < 5; ++i) {
    rig.now_us += kPeriodUs;
    rig.sense();
  }
  slam.release();
  for (int i = 0; i < 200 && rig.ctl->stats().latency_ms.size() <= decisions; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_GT(rig.ctl->stats().latency_ms.size(), decisions);
  EXPECT_GE(rig.ctl->stats().scans_skipped, 5u);
  rig.ctl->shutdown();
  EXPECT_TRUE(fs::exists(fs::path(rig.cfg.map_dir) / "trajectory.tum"));
}

}  // namespace
}  // namespace activeslam::node
