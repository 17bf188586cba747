#pragma once
// The navigation component over LCM: estimates the pose from ODOM (dead reckoning until the
// particle filter lands) and steers with the goal seeker. It ticks once per control step,
// when SCAN and ODOM with the same utime have both arrived, and publishes POSE, POLICY and
// CMD_VEL stamped with that utime. Only robot-side channels are read: never GROUND_TRUTH.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>
#include <optional>
#include <string>

#include "activeslam/bus/bus.hpp"
#include "activeslam/bus/staleness.hpp"
#include "activeslam/nav/goal_seeker.hpp"
#include "activeslam/slam/dead_reckoning.hpp"
#include "activeslam/slam/rbpf_slam.hpp"

namespace activeslam::app {

struct NavParams {
  nav::GoalSeekerParams seeker;
  std::string estimator = "rbpf";          ///< rbpf (FastSLAM) | dead_reckoning
  slam::RbpfParams slam;                   ///< for rbpf
  double map_rate_hz = 1.0;                ///< MAP publishing rate, in sensor time
  std::uint64_t seed = 1;                  ///< seeds the particle filter
  sensors::OdometryParams odometry_noise;  ///< for dead reckoning's covariance
  Pose2 X_RL;                              ///< lidar mount in base_link
  double stale_timeout_s = 0.5;            ///< SCAN or ODOM older than this stops the robot
};

/// The estimator NavParams asks for. Throws std::invalid_argument on an unknown name.
std::unique_ptr<slam::PoseEstimator> make_estimator(const NavParams& params);

class NavNode {
 public:
  /// `wall_clock_utime`: when given (live robot), the time messages are received is read from
  /// it and check_inputs() watches for stale inputs; when empty (lock-step in one process),
  /// message utimes stand in and nothing is ever stale.
  NavNode(bus::Bus& bus, const NavParams& params,
          std::function<std::int64_t()> wall_clock_utime = {});

  /// Call regularly when live: while SCAN or ODOM are stale it publishes zero velocity
  /// (at most every 0.1 s) and says why, once per transition. Returns true while stale.
  bool check_inputs();

  std::uint64_t ticks() const { return ticks_; }
  bool episode_over() const { return episode_over_; }
  const std::optional<slam::PoseEstimate>& last_pose() const { return last_pose_; }
  const slam::PoseEstimator& estimator() const { return *estimator_; }
  /// Every estimate published, in order (for the run's trajectory files).
  const std::vector<slam::PoseEstimate>& estimates() const { return estimates_; }

 private:
  void maybe_tick();

  bus::Bus& bus_;
  NavParams params_;
  nav::GoalSeeker seeker_;
  std::unique_ptr<slam::PoseEstimator> estimator_;
  std::vector<slam::PoseEstimate> estimates_;
  std::int64_t last_map_utime_ = -1;
  bus::StalenessMonitor inputs_;
  std::optional<activeslam::laser_scan_t> scan_;
  std::optional<sensors::OdometryReading> odom_;
  std::optional<activeslam::goal_t> goal_;
  std::optional<std::int64_t> initial_pose_utime_;
  std::int64_t last_tick_utime_ = -1;
  std::optional<slam::PoseEstimate> last_pose_;
  std::optional<activeslam::velocity_command_t> last_cmd_;
  std::uint64_t ticks_ = 0;
  bool episode_over_ = false;
  std::function<std::int64_t()> clock_;
  std::int64_t last_stop_utime_ = 0;
};

}  // namespace activeslam::app
