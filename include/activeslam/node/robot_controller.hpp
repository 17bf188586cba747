#pragma once
// activeslam_robot's control loop, one cycle at a time, and the navigation stack beside it.
// The control side (the caller's thread) owns everything the robot's safety rests on: the
// drivers' bus, the watchdog (stale SCAN/ODOM, or a plan older than plan_timeout_s: zero
// velocity), arrival (stand still at the goal), the safety filter on the latest scan
// (emergency stop, velocity and acceleration limits), CMD_VEL at the control rate and an
// EVENT for each transition; a scan showing an obstacle inside the stop distance stops the
// robot on arrival. FastSLAM and the planner (NavNode) run on a planning thread on a
// private in-process bus of their own, fed the drivers' valid messages, so a slow or
// diverging SLAM update delays the next plan, never the next command or stop. While planning
// is busy, superseded scans are skipped (counted), never queued up.
// Time comes from two clocks (µs), so a test drives the controller with fake ones: a
// monotonic one paces the cycles and measures ages and latencies (a wall-clock step from NTP
// must not stall or burst the control loop), the wall clock stamps what is published.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "activeslam/bus/bus.hpp"
#include "activeslam/bus/staleness.hpp"
#include "activeslam/nav/safety.hpp"
#include "activeslam/node/nav_node.hpp"
#include "activeslam/node/robot_config.hpp"

namespace activeslam::node {

/// The navigation stack's settings for the robot: the config's planner, SLAM and channels,
/// commands left to the controller, one INITIAL_POSE, a driver's clock restart tolerated.
/// Throws ConfigError for a bad SLAM settings file, ConfigError or std::invalid_argument for
/// a missing or mismatched model (checked here, before anything is sent).
NavParams robot_nav_params(const RobotConfig& cfg);

/// What the controller counted, for the deadline report at exit. The safety loop's figures
/// (cycles, periods, wake-ups, stops) and the planning thread's (decisions, latency, skipped
/// scans) are kept apart.
struct ControlStats {
  std::uint64_t cycles = 0;
  std::uint64_t late_wakeups = 0;     ///< cycles that ran more than a period after they were due
  std::uint64_t emergency_stops = 0;  ///< transitions into an emergency stop
  std::uint64_t stale_plan_stops = 0; ///< transitions into a stop for a plan older than plan_timeout_s
  std::vector<double> period_ms;      ///< time between consecutive cycles
  std::uint64_t overruns = 0;         ///< decisions later than a period after their scan
  std::uint64_t scans_skipped = 0;    ///< scans superseded by a newer one while planning was busy
  std::vector<double> latency_ms;     ///< scan arrival to the planner's decision
};

/// How the navigation stack runs beside the control loop.
enum class PlanningThread {
  kOwn,     ///< its own thread (activeslam_robot)
  kInline,  ///< on the caller's thread, each message as it arrives (deterministic tests)
};

class RobotController {
 public:
  using Clock = std::function<std::int64_t()>;  ///< now, µs

  /// Subscribes to the drivers' bus and starts the navigation stack; the first cycle is due
  /// one period after construction. `wall_utime`: µs since the Unix epoch; `monotonic_us`:
  /// any clock that never steps back (read from both threads). `quiet`: nothing on stderr
  /// but errors.
  RobotController(bus::Bus& bus, const RobotConfig& cfg, const NavParams& params, Clock wall_utime,
                  Clock monotonic_us, bool quiet = false, PlanningThread planning = PlanningThread::kOwn);
  /// Stops the planning thread (after its current update).
  ~RobotController();
  RobotController(const RobotController&) = delete;
  RobotController& operator=(const RobotController&) = delete;

  /// Publishes a goal in the map frame (as a GOAL message, like any other sender).
  void send_goal(double x_m, double y_m);
  /// µs left before the next cycle is due (≤ 0: due now).
  std::int64_t until_next_cycle_us() const;
  /// One control cycle at the monotonic clock's now: watchdog, arrival, safety filter, CMD_VEL,
  /// events; asks the planning side for the periodic map save (a failed save is reported and
  /// the robot keeps running). Never waits for the planning thread.
  void cycle();
  /// Between cycles (call it every few ms): the watchdog, so a stale-input stop goes out when
  /// the timeout passes rather than at the next cycle, and what the navigation stack
  /// published (POSE, MAP, POLICY, EVENT) passed on to the drivers' bus.
  void poll();
  /// Zero velocity, the planning thread stopped, the map and trajectory saved, a SHUTDOWN
  /// event, zero velocity last. Throws when the map cannot be saved (after the zero velocity).
  void shutdown();

  /// A copy of the counters (the planning thread adds to them).
  ControlStats stats() const;
  /// The deadline report: the safety loop (cycles, period jitter, late wake-ups, stops) and
  /// planning (decisions, latency median and p99, overruns, skipped scans) apart, bad
  /// messages dropped, out-of-order inputs dropped, clock restarts, INITIAL_POSE ignored.
  std::string summary() const;
  /// The navigation stack. With PlanningThread::kOwn, read it only when no message is in
  /// flight (after shutdown()).
  const NavNode& nav() const { return *nav_; }

 private:
  // A message for the navigation stack, as the control side received it.
  struct Job {
    enum class Kind { kScan, kOdom, kCamera, kOther } kind = Kind::kOther;
    std::int64_t utime = 0;
    std::int64_t arrived_us = 0;  // monotonic
    std::function<void()> publish;  // onto the private bus
  };
  void post(Job job);
  void run_jobs(std::vector<Job> jobs);  // planning side
  void planning_loop();
  void save_map() const;                 // planning side (or after it stopped)
  void publish_event(std::int8_t type, const std::string& detail);
  void publish_cmd(const nav::Twist& t);
  void forward_outputs();
  // The stale-input watchdog at `now`: transitions logged and announced; on going stale
  // between cycles, zero velocity sent at once. Returns whether an input is stale.
  bool watch_inputs(std::int64_t now, bool between_cycles);
  void announce_stop(const std::string& reason);  // an emergency stop's count, EVENT and line

  bus::Bus& bus_;  // the drivers'; the control side only
  RobotConfig cfg_;
  Clock wall_utime_;
  Clock now_us_;  // monotonic
  bool quiet_;
  PlanningThread planning_;
  std::int64_t period_us_;
  nav::SafetyFilter safety_;
  bus::StalenessMonitor inputs_;  // on the monotonic clock
  std::vector<Vec2> scan_points_R_;  // the latest scan's returns in base_link
  std::optional<activeslam::pose_estimate_t> pose_;  // the latest POSE the stack published
  std::optional<activeslam::goal_t> goal_;
  std::int64_t next_us_;
  std::int64_t last_cycle_us_;
  std::int64_t last_save_us_;
  bool was_stale_ = false, arrived_ = false, estopped_ = false, plan_stale_ = false;

  // The planning side: its bus, the stack on it, and what it is working on.
  bus::Bus inner_{bus::kInProcessUrl};
  std::unique_ptr<NavNode> nav_;
  std::int64_t planning_scan_arrived_us_ = -1;

  // Between the two sides.
  mutable std::mutex mu_;
  std::condition_variable wake_;
  std::vector<Job> inbox_;
  std::deque<std::pair<std::string, std::vector<std::uint8_t>>> outbox_;
  ControlStats stats_;
  std::optional<nav::Twist> wish_;
  std::int64_t wish_us_ = 0;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace activeslam::node
