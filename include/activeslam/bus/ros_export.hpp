#pragma once
// An LCM log as ROS messages in an MCAP file (rosbag2's layout), for RViz and Foxglove:
//   SCAN -> /scan (sensor_msgs/LaserScan), ODOM -> /odom (nav_msgs/Odometry),
//   POSE -> /pose (geometry_msgs/PoseWithCovarianceStamped), INITIAL_POSE -> /initialpose,
//   MAP -> /map (nav_msgs/OccupancyGrid), CMD_VEL -> /cmd_vel (geometry_msgs/Twist),
//   GROUND_TRUTH -> /ground_truth (nav_msgs/Odometry, base_link in map),
//   GOAL -> /goal_pose (geometry_msgs/PoseStamped), CAMERA -> /camera/image_raw (rgb8),
//   and /tf (tf2_msgs/TFMessage): map -> odom with each POSE, odom -> base_link and
//   base_link -> laser with each ODOM (REP-105).
// Header stamps are the messages' utime; log times are the LCM log's event times.

#include <cstdint>
#include <map>
#include <string>

#include "activeslam/bus/log.hpp"
#include "activeslam/common/pose2.hpp"

namespace activeslam::bus {

struct RosExportParams {
  Pose2 X_RL;  ///< the lidar's mount in base_link, for base_link -> laser
  std::size_t chunk_bytes = 1 << 20;  ///< MCAP chunks are cut at this size
};

struct RosExportReport {
  std::map<std::string, std::uint64_t> messages;  ///< per ROS topic
  std::map<std::string, std::uint64_t> skipped;   ///< per LCM channel with no ROS topic
  std::map<std::string, std::uint64_t> invalid;   ///< per LCM channel: events that failed the checks
};

/// Writes `log` to `mcap_path`; a path not ending in ".mcap" is a rosbag2 folder (created, or
/// empty), written as FOLDER/NAME_0.mcap and FOLDER/metadata.yaml. Throws std::runtime_error
/// naming the file when it cannot be written. Events that fail decode_checked are counted in
/// `invalid` and left out.
RosExportReport export_mcap(const LogContents& log, const std::string& mcap_path,
                            const RosExportParams& params);

}  // namespace activeslam::bus
