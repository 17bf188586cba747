#pragma once
// activeslam_robot's control loop, one cycle at a time: FastSLAM and the planner (NavNode)
// on the drivers' bus, and every CMD_VEL through the guarantees the robot gives whatever the
// planner asks: the watchdog (stale SCAN/ODOM or a stale plan: zero velocity), arrival (stand
// still at the goal), the safety filter (emergency stop, velocity and acceleration limits),
// the map saved periodically and at shutdown, and an EVENT for each transition.
// Time comes from two clocks (µs), so a test drives the controller with fake ones: a
// monotonic one paces the cycles and measures ages and latencies (a wall-clock step from NTP
// must not stall or burst the control loop), the wall clock stamps what is published and the
// inputs' reception times.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "activeslam/bus/bus.hpp"
#include "activeslam/nav/safety.hpp"
#include "activeslam/node/nav_node.hpp"
#include "activeslam/node/robot_config.hpp"

namespace activeslam::node {

/// The navigation stack's settings for the robot: the config's planner, SLAM and channels,
/// commands left to the controller, one INITIAL_POSE, a driver's clock restart tolerated.
/// Throws ConfigError for a bad SLAM settings file, ConfigError or std::invalid_argument for
/// a missing or mismatched model (checked here, before anything is sent).
NavParams robot_nav_params(const RobotConfig& cfg);

/// What the controller counted, for the deadline report at exit.
struct ControlStats {
  std::uint64_t cycles = 0;
  std::uint64_t late_wakeups = 0;     ///< cycles that ran more than a period after they were due
  std::uint64_t overruns = 0;         ///< decisions later than a period after their scan
  std::uint64_t emergency_stops = 0;  ///< transitions into an emergency stop
  std::vector<double> latency_ms;     ///< scan arrival to the planner's decision
};

class RobotController {
 public:
  using Clock = std::function<std::int64_t()>;  ///< now, µs

  /// Subscribes to the bus and starts the navigation stack; the first cycle is due one
  /// period after construction. `wall_utime`: µs since the Unix epoch; `monotonic_us`: any
  /// clock that never steps back. `quiet`: nothing on stderr but errors.
  RobotController(bus::Bus& bus, const RobotConfig& cfg, const NavParams& params, Clock wall_utime,
                  Clock monotonic_us, bool quiet = false);
  ~RobotController();

  /// Publishes a goal in the map frame (as a GOAL message, like any other sender).
  void send_goal(double x_m, double y_m);
  /// µs left before the next cycle is due (≤ 0: due now).
  std::int64_t until_next_cycle_us() const;
  /// One control cycle at the monotonic clock's now: watchdog, arrival, safety filter, CMD_VEL, events,
  /// the periodic map save (a failed save is reported and the robot keeps running).
  void cycle();
  /// Zero velocity, the map and trajectory saved, a SHUTDOWN event, zero velocity last.
  /// Throws when the map cannot be saved (after the zero velocity went out).
  void shutdown();

  /// The map and the SLAM trajectory into cfg.map_dir, each file written beside and renamed
  /// into place, so a kill while saving leaves the previous complete file.
  void save_map() const;

  const ControlStats& stats() const { return stats_; }
  /// The deadline report: cycles, latency median and p99, overruns, late wake-ups, stops,
  /// bad messages dropped, INITIAL_POSE ignored.
  std::string summary() const;
  const NavNode& nav() const { return *nav_; }

 private:
  void publish_event(std::int8_t type, const std::string& detail);
  void publish_cmd(const nav::Twist& t);

  bus::Bus& bus_;
  RobotConfig cfg_;
  Clock wall_utime_;
  Clock now_us_;  // monotonic
  bool quiet_;
  std::int64_t period_us_;
  std::unique_ptr<NavNode> nav_;
  nav::SafetyFilter safety_;
  ControlStats stats_;
  std::optional<std::int64_t> scan_arrived_us_;
  std::optional<nav::Twist> wish_;
  std::int64_t wish_us_ = 0;
  std::int64_t next_us_;
  std::int64_t last_cycle_us_;
  std::int64_t last_save_us_;
  bool was_stale_ = false, arrived_ = false, estopped_ = false;
};

}  // namespace activeslam::node
