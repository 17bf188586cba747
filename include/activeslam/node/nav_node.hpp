#pragma once
// The navigation stack over LCM, as two components that talk only through messages:
//   SlamNode:    SCAN + ODOM (+ INITIAL_POSE)  ->  POSE every control step, MAP at a rate;
//   PlannerNode: SCAN + POSE + ODOM (+ GOAL)   ->  CMD_VEL and POLICY every control step.
// Each ticks once per control step, when its inputs with the same utime have all arrived,
// and stamps what it publishes with that utime. Neither reads GROUND_TRUTH. NavNode runs both
// on one bus (activeslam_run, activeslam_nav, activeslam_replay).

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "activeslam/bus/bus.hpp"
#include "activeslam/bus/channels.hpp"
#include "activeslam/bus/staleness.hpp"
#include "activeslam/nav/planner.hpp"
#include "activeslam/node/mover_filter.hpp"
#include "activeslam/sensors/depth_net.hpp"
#include "activeslam/slam/dead_reckoning.hpp"
#include "activeslam/slam/rbpf_slam.hpp"

namespace activeslam::node {

struct NavParams {
  nav::PlannerParams planner;               ///< mode, model, goal-seeker settings
  slam::EstimatorKind estimator = slam::EstimatorKind::kRbpf;
  slam::RbpfParams slam;                   ///< for rbpf
  double map_rate_hz = 1.0;                ///< MAP publishing rate, in sensor time
  std::uint64_t seed = 1;                  ///< seeds the particle filter
  sensors::OdometryParams odometry_noise;  ///< for dead reckoning's covariance
  Pose2 X_RL;                              ///< lidar mount in base_link
  double stale_timeout_s = 0.5;            ///< SCAN or ODOM older than this stops the robot
  /// false (activeslam_robot): the planner's commands go to PlannerNode::on_command only,
  /// for a safety filter to send at the control rate; CMD_VEL is not published here.
  bool publish_cmd_vel = true;
  /// true (activeslam_robot): only the first INITIAL_POSE initialises the filter; a later
  /// one (a restarted driver) would throw the map away, so it is counted and ignored.
  bool initial_pose_once = false;
  /// When set: no INITIAL_POSE before the first SCAN starts the filter here (the map frame).
  std::optional<Pose2> default_start;
  std::string log_prefix = "activeslam_nav";  ///< names the program in what it prints
  /// true (activeslam_robot): SCAN/ODOM time going back by more than a second is a driver
  /// that restarted its clock; go on with the map instead of waiting for time to catch up.
  bool accept_clock_restart = false;
  bus::channel::Names channels;             ///< the channels it reads and writes
  /// Camera mode (planner.sensor kCamera): the depth network that turns CAMERA frames into
  /// the pseudo-scan the planner steers on, and the pseudo-scan's settings.
  std::string depth_model = "fcrn_depth";
  sensors::PseudoScanParams pseudo_scan;
  /// rbpf: the filter is given each scan without the returns of what may walk (MoverFilter).
  bool slam_without_movers = true;
  /// Test hook: called after every filter update (activeslam_robot's --test-slam-delay-ms
  /// slows SLAM with it to show the control loop does not wait for it).
  std::function<void()> after_slam_update;
};

/// The estimator NavParams asks for.
std::unique_ptr<slam::PoseEstimator> make_estimator(const NavParams& params);

class SlamNode {
 public:
  SlamNode(bus::Bus& bus, const NavParams& params);
  const slam::PoseEstimator& estimator() const { return *estimator_; }
  /// Every estimate published, in order (for the run's trajectory files).
  const std::vector<slam::PoseEstimate>& estimates() const { return estimates_; }
  std::uint64_t ticks() const { return estimates_.size(); }
  std::uint64_t initial_poses_ignored() const { return initial_poses_ignored_; }
  /// Steps dropped because their time was behind the last one (a late or repeated message).
  std::uint64_t out_of_order() const { return out_of_order_; }
  /// Times SCAN/ODOM time went back so far that the drivers were taken as restarted.
  std::uint64_t clock_restarts() const { return clock_restarts_; }
  /// Beams withheld from the filter because they fell on a track that may walk (MoverFilter).
  std::uint64_t mover_beams() const { return movers_.withheld_beams(); }

 private:
  void maybe_tick();
  bus::Bus& bus_;
  NavParams params_;
  std::uint64_t out_of_order_ = 0, clock_restarts_ = 0;
  std::unique_ptr<slam::PoseEstimator> estimator_;
  std::vector<slam::PoseEstimate> estimates_;
  std::optional<activeslam::laser_scan_t> scan_;
  std::optional<sensors::OdometryReading> odom_;
  std::optional<std::int64_t> initial_pose_utime_;
  std::optional<activeslam::pose_estimate_t> last_pose_msg_;
  bool slam_diverged_ = false;  // as last announced on EVENT
  std::int64_t last_map_utime_ = -1;
  std::uint64_t initial_poses_ignored_ = 0;
  MoverFilter movers_;
};

class PlannerNode {
 public:
  /// `wall_clock_utime`: when given (live robot), reception times are read from it and
  /// check_inputs() watches for stale inputs; when empty (lock-step in one process), message
  /// utimes stand in and nothing is ever stale.
  PlannerNode(bus::Bus& bus, const NavParams& params,
              std::function<std::int64_t()> wall_clock_utime = {});

  /// Call regularly when live: while SCAN or ODOM are stale it publishes zero velocity
  /// (at most every 0.1 s) and says why, once per transition. Returns true while stale.
  bool check_inputs();

  std::uint64_t ticks() const { return ticks_; }
  bool episode_over() const { return episode_over_; }
  /// Steps dropped because their time was behind the last decision's.
  std::uint64_t out_of_order() const { return out_of_order_; }
  const nav::Planner& planner() const { return *planner_; }
  /// The last POSE it steered on.
  const std::optional<activeslam::pose_estimate_t>& last_pose() const { return pose_; }
  const std::optional<activeslam::laser_scan_t>& last_scan() const { return scan_; }
  const std::optional<activeslam::goal_t>& goal() const { return goal_; }
  /// Camera mode: the depth predicted from the last CAMERA frame it steered on (empty before).
  const std::vector<float>& predicted_depth() const { return predicted_depth_; }
  /// Called with every command the planner decides (and the decision), published or not.
  std::function<void(const activeslam::velocity_command_t&, const nav::Decision&)> on_command;

 private:
  void maybe_tick();
  bus::Bus& bus_;
  NavParams params_;
  std::unique_ptr<nav::Planner> planner_;
  std::optional<slam::OccupancyGrid> map_;  // the latest MAP
  bus::StalenessMonitor inputs_;
  std::function<std::int64_t()> clock_;
  std::optional<activeslam::laser_scan_t> scan_;
  std::optional<activeslam::pose_estimate_t> pose_;
  // The latest few ODOM, newest last: a step's odometry is looked up by the scan's utime,
  // since over UDP a repeated older reading can arrive after the newer one.
  std::deque<sensors::OdometryReading> odom_;
  std::optional<activeslam::goal_t> goal_;
  // Camera mode: the depth network and the latest frame.
  std::unique_ptr<sensors::DepthNet> depth_;
  std::optional<activeslam::camera_image_t> image_;
  std::vector<float> predicted_depth_;
  std::int64_t last_tick_utime_ = -1;
  std::optional<activeslam::velocity_command_t> last_cmd_;
  std::uint64_t ticks_ = 0;
  std::uint64_t out_of_order_ = 0;
  bool episode_over_ = false;
  std::int64_t last_stop_utime_ = 0;
};

/// SlamNode and PlannerNode on one bus.
class NavNode {
 public:
  NavNode(bus::Bus& bus, const NavParams& params,
          std::function<std::int64_t()> wall_clock_utime = {})
      : slam_(bus, params), planner_(bus, params, std::move(wall_clock_utime)) {}

  bool check_inputs() { return planner_.check_inputs(); }
  std::uint64_t ticks() const { return planner_.ticks(); }
  bool episode_over() const { return planner_.episode_over(); }
  const slam::PoseEstimator& estimator() const { return slam_.estimator(); }
  const std::vector<slam::PoseEstimate>& estimates() const { return slam_.estimates(); }
  const SlamNode& slam() const { return slam_; }
  const PlannerNode& planner() const { return planner_; }
  PlannerNode& planner() { return planner_; }

 private:
  SlamNode slam_;
  PlannerNode planner_;
};

}  // namespace activeslam::node
