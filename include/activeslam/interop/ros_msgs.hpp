#pragma once
// The ROS messages a run is exported as and a bag is read from, as plain structs with the
// fields of their .msg definitions (ROS 2 names; ROS 1's Header seq is dropped on reading).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace activeslam::interop {

/// builtin_interfaces/Time (ROS 1: time, with the same two fields).
struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
Time time_from_utime(std::int64_t utime);
std::int64_t utime_of(const Time& t);  ///< µs, rounded down

struct Header {
  Time stamp;
  std::string frame_id;
};

struct Vector3 {
  double x = 0, y = 0, z = 0;
};
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
};
Quaternion quaternion_from_yaw(double yaw_rad);
double yaw_of(const Quaternion& q);  ///< rotation about z (REP-103), for planar poses

struct Pose {
  Vector3 position;
  Quaternion orientation;
};
struct Twist {
  Vector3 linear, angular;
};
struct PoseWithCovariance {
  Pose pose;
  std::array<double, 36> covariance{};  ///< row-major over (x, y, z, roll, pitch, yaw)
};
struct TwistWithCovariance {
  Twist twist;
  std::array<double, 36> covariance{};
};

/// sensor_msgs/LaserScan
struct LaserScan {
  Header header;
  float angle_min = 0, angle_max = 0, angle_increment = 0;
  float time_increment = 0, scan_time = 0;
  float range_min = 0, range_max = 0;
  std::vector<float> ranges, intensities;
};

/// nav_msgs/Odometry
struct Odometry {
  Header header;
  std::string child_frame_id;
  PoseWithCovariance pose;
  TwistWithCovariance twist;
};

/// geometry_msgs/PoseWithCovarianceStamped
struct PoseWithCovarianceStamped {
  Header header;
  PoseWithCovariance pose;
};

/// geometry_msgs/PoseStamped
struct PoseStamped {
  Header header;
  Pose pose;
};

/// sensor_msgs/Image
struct Image {
  Header header;
  std::uint32_t height = 0, width = 0;
  std::string encoding;          ///< "rgb8", ...
  std::uint8_t is_bigendian = 0;
  std::uint32_t step = 0;        ///< bytes per row
  std::vector<std::uint8_t> data;
};

/// nav_msgs/OccupancyGrid (info: nav_msgs/MapMetaData)
struct OccupancyGrid {
  Header header;
  Time map_load_time;
  float resolution = 0;
  std::uint32_t width = 0, height = 0;
  Pose origin;
  std::vector<std::int8_t> data;
};

/// geometry_msgs/TransformStamped
struct TransformStamped {
  Header header;
  std::string child_frame_id;
  Vector3 translation;
  Quaternion rotation;
};
/// tf2_msgs/TFMessage
struct TFMessage {
  std::vector<TransformStamped> transforms;
};

/// The message types, as ROS 2 names them ("sensor_msgs/msg/LaserScan").
enum class RosType {
  kLaserScan,
  kOdometry,
  kPoseWithCovarianceStamped,
  kOccupancyGrid,
  kTFMessage,
  kTwist,
  kPoseStamped,
  kImage,
};

/// "sensor_msgs/msg/LaserScan"
std::string ros2_name(RosType t);
/// "sensor_msgs/LaserScan"
std::string ros1_name(RosType t);
/// True for either spelling of t's name.
bool is_type(const std::string& name, RosType t);

/// The message definition as rosbag2 stores it in an MCAP schema (encoding "ros2msg"): the
/// type's .msg text, then each type it uses once, after a line of 80 '=' and "MSG: pkg/Type".
const std::string& ros2msg_definition(RosType t);

}  // namespace activeslam::interop
