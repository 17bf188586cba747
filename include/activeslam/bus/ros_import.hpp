#pragma once
// Recorded ROS data (a ROS 1 bag, an MCAP file, a rosbag2 folder) as the SLAM component's
// inputs: each sensor_msgs/LaserScan paired with nav_msgs/Odometry at its stamp.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/interop/bag.hpp"
#include "activeslam/slam/rawlog.hpp"

namespace activeslam::bus {

struct RosImportParams {
  std::string scan_topic = "/scan";                ///< sensor_msgs/LaserScan
  std::string odom_topic = "/odom";                ///< nav_msgs/Odometry, base_link in odom
  std::vector<std::string> tf_topics = {"/tf", "/tf_static"};  ///< for base_link -> laser
  std::string initial_pose_topic = "/initialpose"; ///< PoseWithCovarianceStamped, optional
  std::string ground_truth_topic = "/ground_truth";///< nav_msgs/Odometry in map, optional
  /// The laser's mount in base_link when no transform in the bag gives it.
  std::optional<Pose2> lidar_mount;
  /// A scan is paired with odometry interpolated between the two readings around its stamp
  /// when they are at most this far apart; a scan outside the odometry is left out.
  double max_odom_gap_s = 0.5;
};

struct RosImport {
  slam::Rawlog log;                  ///< steps at the scans' stamps (µs, first_utime 0)
  std::optional<Pose2> X_MR_start;   ///< the first message on initial_pose_topic
  std::vector<std::pair<double, Pose2>> ground_truth;  ///< (stamp s, pose) from ground_truth_topic
  std::size_t scans = 0;             ///< on scan_topic
  std::size_t scans_unpaired = 0;    ///< left out: no odometry around their stamp
  std::string laser_frame, base_frame;
  bool mount_from_tf = false;
};

/// Throws std::runtime_error naming the bag and the topic when a topic is missing, has
/// another type or an unknown encoding, has no messages, or holds a message that does not
/// decode or has impossible values (naming the field and value); and when no transform from
/// the odometry's child frame to the scans' frame is in the bag and params.lidar_mount is
/// empty.
RosImport import_bag(const interop::Bag& bag, const RosImportParams& params);

}  // namespace activeslam::bus
